include(Catch)
# THERMODEM_TEST_SCOPE: `all` (the default) registers every test; `engine` only the tests that
# run the libraries inside the test process (tests/unit, physics, checkpoint, stepper), without
# the driver, the FMU, the Python module or the scripts. The CI's ThreadSanitizer build compiles
# that half of the tree in its time (tools/sanitize.sh ci-tsan).
set(THERMODEM_TEST_SCOPE all CACHE STRING "tests to build and register: all, or engine (the in-process library tests)")
set_property(CACHE THERMODEM_TEST_SCOPE PROPERTY STRINGS all engine)
if(NOT THERMODEM_TEST_SCOPE MATCHES "^(all|engine)$")
  message(FATAL_ERROR "THERMODEM_TEST_SCOPE is '${THERMODEM_TEST_SCOPE}'; expected all or engine")
endif()
if(NOT THERMODEM_FMU AND NOT THERMODEM_TEST_SCOPE STREQUAL "engine")
  message(FATAL_ERROR "THERMODEM_FMU is OFF, but the whole suite (THERMODEM_TEST_SCOPE=all) tests the FMUs: "
                      "use -DTHERMODEM_TEST_SCOPE=engine or -DTHERMODEM_TESTS=OFF")
endif()
if(THERMODEM_FUZZ AND NOT THERMODEM_FMU)
  message(FATAL_ERROR "THERMODEM_FUZZ fuzzes the FMU and its importer too: it needs THERMODEM_FMU=ON")
endif()
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER TEST_SOURCES EXCLUDE REGEX "/tests/fuzz/")  # the fuzz targets (fuzz/CMakeLists.txt)
if(THERMODEM_TEST_SCOPE STREQUAL "engine")
  list(FILTER TEST_SOURCES INCLUDE REGEX "/tests/(unit|physics|checkpoint|stepper)/")
endif()
add_executable(thermodem_tests main.cpp ${TEST_SOURCES})
target_include_directories(thermodem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(thermodem_tests PRIVATE dem_static dem dem_scenario dem_checkpoints Catch2::Catch2 nlohmann_json::nlohmann_json)
if(THERMODEM_TEST_SCOPE STREQUAL "all")
  # The FMI tests load the built archives through the master library (unzip + dlopen); the guard
  # tests edit serialized FMU states with its codec (thermodem_fmu_state); the sample cache's
  # tests call setup/ (dem_setup).
  target_link_libraries(thermodem_tests PRIVATE fmi_master thermodem_fmu_state dem_setup)
  add_dependencies(thermodem_tests fmu)
endif()
target_compile_definitions(thermodem_tests PRIVATE
  THERMODEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  THERMODEM_BINARY="$<TARGET_FILE:thermodem>"
  THERMODEM_BUILD_DIR="${CMAKE_BINARY_DIR}"
  THERMODEM_FMU2="${CMAKE_BINARY_DIR}/fmu/thermodem.fmu"
  THERMODEM_FMU3="${CMAKE_BINARY_DIR}/fmu/thermodem-fmi3.fmu")
if(THERMODEM_MPI)  # the sweep tests under mpirun
  target_compile_definitions(thermodem_tests PRIVATE THERMODEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# Sanitizer builds (THERMODEM_SANITIZE, docs/reliability.md): every test runs with the
# sanitizers' options (SANITIZER_ENV), reports go to ${SANITIZER_REPORTS} as well, and the
# tests know (THERMODEM_SANITIZED) so that the few long ones can take a smaller sample.
include(${PROJECT_SOURCE_DIR}/tools/sanitizers/sanitizer_env.cmake)
if(THERMODEM_SANITIZE)
  target_compile_definitions(thermodem_tests PRIVATE THERMODEM_SANITIZED=1)
endif()
# Coverage builds (tools/coverage.sh): every binary holds the paths of its gcov data files.
if(THERMODEM_COVERAGE)
  target_compile_definitions(thermodem_tests PRIVATE THERMODEM_COVERAGE_BUILD=1)
endif()

# ctest runs two tests at once (one per core); each runs its engine on one thread unless the
# test itself asks for more (the thread-determinism tests), so the cores are not oversubscribed.
# Under ThreadSanitizer only those run: the tests whose name says "thread" or that carry the
# tag [threads] or [determinism] (each runs the engine, the builder or a CLI run on several
# threads), on two threads by default.
# The environment reaches each discovered test through the test binary's launcher (`cmake -E
# env`, the CROSSCOMPILING_EMULATOR that catch_discover_tests puts before the binary, at discovery
# too): catch_discover_tests' PROPERTIES flattens an ENVIRONMENT list, so that only its first
# variable would be set.
if(THERMODEM_SANITIZE MATCHES "thread")
  set(test_threads 2)
  set(test_spec TEST_SPEC "*thread*,[threads],[determinism]")
  set(test_timeout 1800)
elseif(THERMODEM_SANITIZE)
  # ASan + UBSan make the engine 20-30 times slower: the Selsing test's 10,000-element cooling
  # takes over 15 min there.
  set(test_threads 1)
  set(test_spec)
  set(test_timeout 3600)
else()
  set(test_threads 1)
  set(test_spec)
  set(test_timeout 900)
endif()
set_target_properties(thermodem_tests PROPERTIES CROSSCOMPILING_EMULATOR
  "${CMAKE_COMMAND};-E;env;OMP_NUM_THREADS=${test_threads};OMP_WAIT_POLICY=passive;${SANITIZER_ENV}")
# Two tiers: `ctest -L fast` (every test under about 3 s here: under 2 min on 2 cores) and the
# tests tagged [slow] (label slow); plain `ctest` runs both. Under ThreadSanitizer only the
# threaded tests, in one tier.
if(test_spec)
  catch_discover_tests(thermodem_tests ${test_spec} PROPERTIES TIMEOUT ${test_timeout})
else()
  catch_discover_tests(thermodem_tests TEST_SPEC "~[slow]" PROPERTIES TIMEOUT ${test_timeout} LABELS fast)
  catch_discover_tests(thermodem_tests TEST_SPEC "[slow]" PROPERTIES TIMEOUT ${test_timeout} LABELS slow)
endif()

# The include graph between the top-level folders and between the engine's folders: no include
# climbs a layer, no cycle (the layers: tools/check_layers.py). Reads the sources only.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME layers.include_graph COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check_layers.py
                                           ${PROJECT_SOURCE_DIR})
set_tests_properties(layers.include_graph PROPERTIES LABELS fast)

# The libFuzzer targets, their short runs (label fuzz) and the replay of their saved crashes.
if(THERMODEM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(THERMODEM_TEST_SCOPE STREQUAL "engine")
  return()  # the tests below run the driver, the FMU, the Python module, the scripts or a cross compiler
endif()

# The engine compiles off x86-64 with its portable loops (core/isa.hpp): its sources through
# Debian's aarch64 cross compiler (g++-aarch64-linux-gnu), skipped where it is not installed.
add_test(NAME portable.aarch64_engine_compiles
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/portable/cross_compile_engine.sh aarch64-linux-gnu-g++
                 ${PROJECT_SOURCE_DIR} ${THERMODEM_INCLUDE_DIR} ${CMAKE_BINARY_DIR}/portable/aarch64)
set_tests_properties(portable.aarch64_engine_compiles PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# The installed package from an outside project (examples/embedding, docs/embedding.md). Not in
# sanitizer or coverage builds: their libraries need the instrumented link the outside project
# does not ask for.
if(NOT THERMODEM_SANITIZE AND NOT THERMODEM_COVERAGE)
  add_test(NAME embedding.outside_project
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/embedding/outside_project_test.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/embedding)
  set_tests_properties(embedding.outside_project PROPERTIES TIMEOUT 900
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
endif()

# The Python module's tests (tests/python, one ctest test per test method) and examples, with
# Debian's Python and the module from build/python.
if(TARGET thermodem_python)
  set(PYTHON_TEST_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "THERMODEM_BINARY=$<TARGET_FILE:thermodem>"
      "THERMODEM_BUILD_DIR=${CMAKE_BINARY_DIR}" "OMP_NUM_THREADS=1" "OMP_WAIT_POLICY=passive" "MPLBACKEND=Agg"
      ${SANITIZER_PYTHON_ENV})
  foreach(suite IN ITEMS "test_thermodem.ModuleTest" "test_thermal.ThermalTest")
    string(REGEX REPLACE "\\..*" "" module "${suite}")
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/python/${module}.py PYTHON_TESTS REGEX "^    def test_")
    foreach(line IN LISTS PYTHON_TESTS)
      string(REGEX REPLACE "^    def (test_[a-z0-9_]+).*" "\\1" name "${line}")
      add_test(NAME python.${name}
               COMMAND ${THERMODEM_PYTHON_EXECUTABLE} -m unittest -v ${suite}.${name}
               WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
      set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${PYTHON_TEST_ENV}" TIMEOUT 600)
    endforeach()
  endforeach()
  # `cmake --install` into a fresh prefix, then the module imported from there, away from the tree.
  add_test(NAME python.installed_module_imports
           COMMAND sh -c "rm -rf \"$1\" && ${CMAKE_COMMAND} --install \"$2\" --prefix \"$1\" >/dev/null && cd / && PYTHONPATH=\"$1/$3\" \"$4\" -c \"import thermodem, sys; assert thermodem.__file__.startswith(sys.argv[1]), thermodem.__file__; print(thermodem.__file__, thermodem.bounds(0.3)['E_lower_Pa'])\" \"$1\" && test -x \"$1/bin/thermodem\""
                   sh ${CMAKE_BINARY_DIR}/install-test ${CMAKE_BINARY_DIR} ${THERMODEM_PYTHON_INSTALL_DIR}
                   ${THERMODEM_PYTHON_EXECUTABLE})
  if(SANITIZER_PYTHON_ENV)
    set_tests_properties(python.installed_module_imports PROPERTIES ENVIRONMENT "${SANITIZER_PYTHON_ENV}")
  endif()
  # pip install --no-build-isolation . into a fresh venv (setup.py builds in this build folder),
  # then the docs/python.md example from another folder with the venv's module.
  add_test(NAME python.pip_install
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install_test.sh ${THERMODEM_PYTHON_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/pip_install)
  set_tests_properties(python.pip_install PROPERTIES TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  foreach(example cooling sweep)
    add_test(NAME python.example_${example}
             COMMAND ${THERMODEM_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${example}.py
                     --elements 400 --out ${CMAKE_BINARY_DIR}/examples/${example})
    set_tests_properties(python.example_${example} PROPERTIES ENVIRONMENT "${PYTHON_TEST_ENV}" TIMEOUT 600)
  endforeach()
endif()

# Injected file-system faults on `thermodem run` (tests/faults/fault_injection_test.sh): a full
# disk during a checkpoint write, a read-only --out, the checkpoint folder removed under a running
# run; tmpfs mounts in a private mount namespace, skipped (77) where unshare is not allowed.
find_program(UNSHARE unshare)
find_program(H5DIFF h5diff)
if(UNSHARE AND H5DIFF)
  foreach(fault disk_full read_only deleted)
    add_test(NAME faults.${fault}
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/faults/fault_injection_test.sh $<TARGET_FILE:thermodem>
                     ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/faults/${fault} ${fault})
    set_tests_properties(faults.${fault} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                         ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  endforeach()
  # A disk reporting a write error at an fsync: the C library's fsync interposed (LD_PRELOAD).
  add_library(fail_fsync MODULE faults/fail_fsync.c)
  target_link_libraries(fail_fsync PRIVATE ${CMAKE_DL_LIBS})
  add_dependencies(thermodem_tests fail_fsync)  # built with the tests, as the test needs it
  add_test(NAME faults.fsync_failed
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/faults/fault_injection_test.sh $<TARGET_FILE:thermodem>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/faults/fsync_failed fsync_failed $<TARGET_FILE:fail_fsync>)
  set_tests_properties(faults.fsync_failed PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
else()
  message(WARNING "unshare or h5diff not found: the fault-injection tests are not registered")
endif()

# Every sweep file under scenarios/ (a file with a top-level `vary:`) parses and lists its runs: its
# base scenario, each override's key and value, every run's scenario checked (`sweep --dry-run`).
file(GLOB_RECURSE SWEEP_FILES ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
foreach(sweep_file ${SWEEP_FILES})
  file(STRINGS ${sweep_file} vary_line REGEX "^vary:")
  if(vary_line)
    get_filename_component(sweep_name ${sweep_file} NAME_WE)
    add_test(NAME sweep_file.${sweep_name}
             COMMAND thermodem sweep ${sweep_file} --dry-run --out ${CMAKE_BINARY_DIR}/sweep_dry_run/${sweep_name})
  endif()
endforeach()

# The README's thermodem command lines: each subcommand and option one the driver has, the cheap
# ones and the code blocks' run/inspect/export lines run (a run on a tiny sample), docs/scenarios.md
# the output of `thermodem keys` (tests/readme/readme_commands_test.py; about 3 s: slow).
find_program(README_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(README_PYTHON)
  add_test(NAME readme.commands
           COMMAND ${README_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/readme/readme_commands_test.py $<TARGET_FILE:thermodem>
                   ${PROJECT_SOURCE_DIR})
endif()

# docs/cli.md is the output of `thermodem commands` (every command's --help), as docs/scenarios.md
# is that of `thermodem keys`: the test fails when an option or a help text changed without it.
# Built without the FMUs the driver has no `cosim`, so the reference would differ: not checked there.
if(THERMODEM_FMU)
  add_test(NAME docs.cli
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:thermodem> -DSUBCOMMAND=commands -DDOC=${PROJECT_SOURCE_DIR}/docs/cli.md
                   "-DREGENERATE=build/bin/thermodem commands > docs/cli.md" -P ${CMAKE_CURRENT_SOURCE_DIR}/readme/generated_doc_test.cmake)
endif()

# tools/plot_paper.py and tools/paper_tables.py (Debian's matplotlib) on a 4-run reduced sweep of scenarios/paper/two_phase.yaml
# (200 elements): Figures 14-16 as PNGs, and exit 2 for folders it cannot draw.
if(DEFINED THERMODEM_PYTHON_EXECUTABLE)
  set(PLOT_PAPER_PYTHON ${THERMODEM_PYTHON_EXECUTABLE})
else()
  find_program(PLOT_PAPER_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
endif()
if(PLOT_PAPER_PYTHON)
  add_test(NAME plot_paper.reduced_sweep
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/python/plot_paper_test.sh $<TARGET_FILE:thermodem>
                   ${PLOT_PAPER_PYTHON} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/plot_paper)
  set_tests_properties(plot_paper.reduced_sweep PROPERTIES TIMEOUT 300
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;MPLBACKEND=Agg")
  # tools/plot_run.py and plot_history.py on a small default run and a small thermal cycle: what
  # they drew (plots/plots.json) against summary.json, breaks.csv and history.csv.
  add_test(NAME plot_run.default_and_cycle
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/python/plot_run_test.sh $<TARGET_FILE:thermodem>
                   ${PLOT_PAPER_PYTHON} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/plot_run)
  set_tests_properties(plot_run.default_and_cycle PROPERTIES TIMEOUT 600
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;MPLBACKEND=Agg")
  # tools/plot_sweep.py on a 2-run sweep: what it drew against table.csv and results.csv.
  add_test(NAME plot_sweep.two_seeds
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/python/plot_sweep_test.sh $<TARGET_FILE:thermodem>
                   ${PLOT_PAPER_PYTHON} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/plot_sweep)
  set_tests_properties(plot_sweep.two_seeds PROPERTIES TIMEOUT 300
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;MPLBACKEND=Agg")
  # tools/plot_thermal.py on two small slab runs and a 2-run quench sweep made in the test.
  add_test(NAME plot_thermal.profiles_and_critical
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/python/plot_thermal_test.sh $<TARGET_FILE:thermodem>
                   ${PLOT_PAPER_PYTHON} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/plot_thermal)
  set_tests_properties(plot_thermal.profiles_and_critical PROPERTIES TIMEOUT 600
                       ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;MPLBACKEND=Agg")
else()
  message(WARNING "/usr/bin/python3 not found (tools/install-deps.sh installs Debian's python3-matplotlib): "
                  "the plot_paper.py and plot_run.py tests are not registered")
endif()

# ParaView (Debian's paraview + python3-paraview, under Xvfb): the default run's snapshots
# opened by pvbatch, checked against summary.json and breaks.csv, and the crack network drawn.
find_program(PVBATCH pvbatch)
find_program(XVFB_RUN xvfb-run)
if(PVBATCH AND XVFB_RUN AND NOT THERMODEM_SANITIZE MATCHES "thread")
  add_test(NAME paraview.crack_network
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/paraview/crack_network_test.sh $<TARGET_FILE:thermodem> ${PVBATCH}
                   ${XVFB_RUN} ${PROJECT_SOURCE_DIR}/tools/paraview/crack_network.py
                   ${CMAKE_BINARY_DIR}/paraview)
  set_tests_properties(paraview.crack_network PROPERTIES TIMEOUT 900 ENVIRONMENT "OMP_NUM_THREADS=1;${SANITIZER_ENV}")
elseif(NOT THERMODEM_SANITIZE MATCHES "thread")
  message(WARNING "pvbatch or xvfb-run not found (tools/install-deps.sh installs them): the ParaView test is not registered")
endif()

# The tiers of the tests registered here (the Catch2 tests have theirs from their tags, above).
set(SLOW_SCRIPT_TESTS python.example_cooling python.example_sweep python.pip_install readme.commands faults.disk_full plot_paper.reduced_sweep
    plot_sweep.two_seeds plot_thermal.profiles_and_critical
    plot_run.default_and_cycle paraview.crack_network embedding.outside_project portable.aarch64_engine_compiles)
get_property(script_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS script_tests)
  if(t IN_LIST SLOW_SCRIPT_TESTS)
    set_property(TEST ${t} APPEND PROPERTY LABELS slow)
  else()
    set_property(TEST ${t} APPEND PROPERTY LABELS fast)
  endif()
endforeach()
