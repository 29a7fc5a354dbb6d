# The thermodem driver (tools/driver/, the library thermodem_driver) and its commands
# (tools/cli/, the `thermodem` executable).
find_package(nlohmann_json 3 REQUIRED)

# The bundled default scenario is compiled in, so `thermodem run` works from any folder.
file(READ ${PROJECT_SOURCE_DIR}/scenarios/default.yaml THERMODEM_DEFAULT_SCENARIO)
configure_file(driver/default_scenario.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_scenario.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/default.yaml)

# The driver: runs a scenario's stages into a run folder (run, resume, branch, replay's re-run),
# its outputs (time series, history, snapshots, checkpoints), sweeps of child runs, the
# calibration and the bounds table. The commands and the Python module (run(), bounds(),
# snapshots) link it; it knows no command line.
file(GLOB DRIVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/driver/*.cpp)
add_library(thermodem_driver STATIC ${DRIVER_SOURCES})
target_include_directories(thermodem_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(thermodem_driver PUBLIC dem_setup dem_static dem dem_scenario dem_checkpoints
                      nlohmann_json::nlohmann_json)
# sweep_comm.cpp is the only MPI user.
if(THERMODEM_MPI)
  set_property(SOURCE driver/sweep_comm.cpp APPEND PROPERTY COMPILE_DEFINITIONS THERMODEM_HAVE_MPI)
  target_link_libraries(thermodem_driver PRIVATE MPI::MPI_C)
endif()

# The commands (argument parsing, exit codes, printing), everything of cli/ but main.cpp.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
if(NOT THERMODEM_FMU)  # `thermodem cosim` drives FMUs through the importer (fmi_wrapper/master)
  list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/cosim_command.cpp)
endif()
add_library(thermodem_cli STATIC ${CLI_SOURCES})
# thermodem_fmu_state: inspect reads FMU states (built with or without THERMODEM_FMU).
target_link_libraries(thermodem_cli PUBLIC thermodem_driver thermodem_fmu_state CLI11::CLI11)
if(THERMODEM_FMU)
  target_link_libraries(thermodem_cli PUBLIC fmi_master)
  target_compile_definitions(thermodem_cli PUBLIC THERMODEM_HAVE_FMI)
endif()
add_executable(thermodem cli/main.cpp)
target_link_libraries(thermodem PRIVATE thermodem_cli)
# One core's bandwidth against the number of streamed arrays (BENCHMARKS.md); not run by CI.
add_executable(stream_bench microbench/streams.cpp)
target_compile_options(stream_bench PRIVATE -march=native)
# The element stresses' scatter under a uniform equibiaxial stress (docs/thermal.md); not run by CI.
add_executable(shock_scatter microbench/shock_scatter.cpp)
target_link_libraries(shock_scatter PRIVATE dem_setup dem_static)
# The conduction's cost against the mechanics' (docs/thermal.md); not run by CI.
add_executable(conduction_cost microbench/conduction_cost.cpp)
target_link_libraries(conduction_cost PRIVATE dem_setup dem_static)
