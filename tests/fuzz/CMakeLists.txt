# libFuzzer targets of every reader of outside bytes (docs/reliability.md, "Fuzzing"), built
# with THERMODEM_FUZZ in a THERMODEM_SANITIZE=address,undefined build (tools/fuzz.sh):
#
#   fuzz_<name>            the target (run it on files to replay them, on folders to fuzz)
#   fuzz_seed_state_buffer writes the state buffer of a checkpoint file (a seed)
#   ctest -L fuzz          fuzz.seeds (writes the binary seeds from a tiny run), then
#                          fuzz.<name>: THERMODEM_FUZZ_SECONDS of fuzzing from the seeds, and
#                          fuzz.<name>.regressions: the saved inputs of every crash fixed
#
# The readers' libraries are instrumented for coverage (-fsanitize=fuzzer-no-link); the
# engine, and the libraries of Debian (yaml-cpp, HDF5, Boost.Serialization, pugixml), are not:
# the fuzzer is guided by this project's reader code.
set(THERMODEM_FUZZ_SECONDS 30 CACHE STRING "seconds of fuzzing per target in ctest's fuzz.<name> tests")

foreach(lib dem_scenario dem_checkpoints fmi_master thermodem_fmu thermodem_fmu_table dem_setup)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

set(FUZZ_TARGETS scenario overrides schedule_csv model_description sample_file checkpoint_hdf5 state_buffer
    fmu_state fmu_strings)
set(fuzz_libs_scenario dem_scenario)
set(fuzz_libs_overrides dem_scenario)
set(fuzz_libs_schedule_csv dem_scenario fmi_master)
set(fuzz_libs_model_description fmi_master)
set(fuzz_libs_sample_file dem_checkpoints dem)
set(fuzz_libs_checkpoint_hdf5 dem_checkpoints dem)
set(fuzz_libs_state_buffer dem_checkpoints dem)
set(fuzz_libs_fmu_state thermodem_fmu thermodem_fmu_table dem_setup dem_checkpoints)
set(fuzz_libs_fmu_strings thermodem_fmu thermodem_fmu_table dem_setup dem_checkpoints)

foreach(name IN LISTS FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/fmi_wrapper)
  target_compile_definitions(fuzz_${name} PRIVATE THERMODEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(fuzz_${name} PRIVATE ${fuzz_libs_${name}})
endforeach()

add_executable(fuzz_seed_state_buffer seed_state_buffer.cpp)
target_link_libraries(fuzz_seed_state_buffer PRIVATE dem_checkpoints)
list(TRANSFORM FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE fuzz_executables)
add_custom_target(fuzz_targets)  # every target of this folder: tools/sanitize.sh ci-asan
add_dependencies(fuzz_targets ${fuzz_executables} fuzz_seed_state_buffer)

# Seeds: the project's own files (committed text seeds in seeds/<name>/, scenarios/, the
# generated modelDescription.xml files) and the binary files fuzz.seeds writes from a tiny run.
set(FUZZ_DIR ${CMAKE_BINARY_DIR}/fuzz)
set(SEEDS ${FUZZ_DIR}/seeds)
set(seeds_scenario ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/fmi_wrapper/resources
    ${PROJECT_SOURCE_DIR}/tests/fmi/data ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(seeds_overrides ${CMAKE_CURRENT_SOURCE_DIR}/seeds/overrides)
set(seeds_schedule_csv ${CMAKE_CURRENT_SOURCE_DIR}/seeds/schedule_csv)
set(seeds_model_description ${SEEDS}/model_description)
set(seeds_sample_file ${SEEDS}/sample_file)
set(seeds_checkpoint_hdf5 ${SEEDS}/checkpoint_hdf5)
set(seeds_state_buffer ${SEEDS}/state_buffer)
set(seeds_fmu_state ${SEEDS}/fmu_state)
set(seeds_fmu_strings ${CMAKE_CURRENT_SOURCE_DIR}/seeds/fmu_strings)

add_test(NAME fuzz.seeds
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.sh $<TARGET_FILE:thermodem> $<TARGET_FILE:fuzz_seed_state_buffer>
                 ${CMAKE_BINARY_DIR}/fmu/thermodem.fmu ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny.yaml ${CMAKE_BINARY_DIR}/fmu ${SEEDS})
set_tests_properties(fuzz.seeds PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_seeds TIMEOUT 600
                     ENVIRONMENT "OMP_NUM_THREADS=1;${SANITIZER_ENV}")

# The HDF5 readers' targets keep the suite's allocator_may_return_null=1
# (tools/sanitizers/sanitizer_env.cmake), as HDF5 asks malloc for what a damaged header
# announces and handles its NULL, and unwind allocation stacks whole, for lsan.supp's HDF5
# entry by its function. In the others an allocation of an impossible size is thermodem's own
# and a finding (it ends the run), and allocation stacks are unwound the fast way, as in the
# suite (yaml-cpp allocates per node: whole stacks cost 25 times the runs).
set(FUZZ_HDF5_TARGETS sample_file checkpoint_hdf5)
foreach(name IN LISTS FUZZ_TARGETS)
  set(env "OMP_NUM_THREADS=1;${SANITIZER_ENV}")
  string(REPLACE "lsan-suite.supp" "lsan.supp" env "${env}")  # the HDF5 entry by its function
  if(name IN_LIST FUZZ_HDF5_TARGETS)
    string(REPLACE "allocator_may_return_null=1" "allocator_may_return_null=1:fast_unwind_on_malloc=0" env "${env}")
  else()
    string(REPLACE "allocator_may_return_null=1" "allocator_may_return_null=0" env "${env}")
  endif()
  set(corpus ${FUZZ_DIR}/corpus/${name})
  set(artifacts ${FUZZ_DIR}/artifacts/${name})
  file(MAKE_DIRECTORY ${corpus} ${artifacts} ${FUZZ_DIR}/logs)
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/dict/${name}.dict)
  endif()
  # New inputs go to the corpus folder (kept between runs of this build); a crash's input to
  # the artifacts folder, named in the output.
  add_test(NAME fuzz.${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh ${FUZZ_DIR}/logs/${name}.log
                   $<TARGET_FILE:fuzz_${name}> -max_total_time=${THERMODEM_FUZZ_SECONDS} -timeout=30 -rss_limit_mb=2560
                   -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix=${artifacts}/ ${dict}
                   ${corpus} ${seeds_${name}})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_seeds
                       TIMEOUT 900 ENVIRONMENT "${env}")
  file(GLOB regressions CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
  if(regressions)
    add_test(NAME fuzz.${name}.regressions COMMAND fuzz_${name} ${regressions})
    set_tests_properties(fuzz.${name}.regressions PROPERTIES LABELS fuzz TIMEOUT 300 ENVIRONMENT "${env}")
  endif()
endforeach()
