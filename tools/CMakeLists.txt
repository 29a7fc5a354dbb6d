# The thermodem command-line driver.
find_package(nlohmann_json 3 REQUIRED)

# The bundled default scenario is compiled in, so `thermodem run` works from any folder.
file(READ ${PROJECT_SOURCE_DIR}/scenarios/default.yaml THERMODEM_DEFAULT_SCENARIO)
configure_file(cli/default_scenario.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/default_scenario.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/default.yaml)

# The driver's commands as a library (everything but main.cpp): the `thermodem` executable and
# the Python module (tools/python: run(), bounds(), snapshots) link it.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
if(NOT THERMODEM_FMU)  # `thermodem cosim` drives FMUs through the importer (fmi_wrapper/master)
  list(REMOVE_ITEM CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/cosim_command.cpp)
endif()
add_library(thermodem_cli STATIC ${CLI_SOURCES})
target_include_directories(thermodem_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
# thermodem_fmu_state: inspect reads FMU states (built with or without THERMODEM_FMU).
target_link_libraries(thermodem_cli PUBLIC dem_setup dem_static dem dem_scenario dem_checkpoints thermodem_fmu_state CLI11::CLI11
                      nlohmann_json::nlohmann_json)
if(THERMODEM_FMU)
  target_link_libraries(thermodem_cli PUBLIC fmi_master)
  target_compile_definitions(thermodem_cli PUBLIC THERMODEM_HAVE_FMI)
endif()
add_executable(thermodem cli/main.cpp)
target_link_libraries(thermodem PRIVATE thermodem_cli)
# sweep_comm.cpp is the only MPI user.
if(THERMODEM_MPI)
  set_property(SOURCE cli/sweep_comm.cpp APPEND PROPERTY COMPILE_DEFINITIONS THERMODEM_HAVE_MPI)
  target_link_libraries(thermodem_cli PRIVATE MPI::MPI_C)
endif()

# One core's bandwidth against the number of streamed arrays (BENCHMARKS.md); not run by CI.
add_executable(stream_bench microbench/streams.cpp)
target_compile_options(stream_bench PRIVATE -march=native)
