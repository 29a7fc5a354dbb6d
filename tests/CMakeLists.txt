include(Catch)
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_executable(thermodem_tests main.cpp ${TEST_SOURCES})
target_include_directories(thermodem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(thermodem_tests PRIVATE dem dem_scenario dem_checkpoints fmi_master Catch2::Catch2 nlohmann_json::nlohmann_json)
# The FMI tests load the built archives through the master library (unzip + dlopen).
add_dependencies(thermodem_tests fmu)
target_compile_definitions(thermodem_tests PRIVATE
  THERMODEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  THERMODEM_BINARY="$<TARGET_FILE:thermodem>"
  THERMODEM_BUILD_DIR="${CMAKE_BINARY_DIR}"
  THERMODEM_FMU2="${CMAKE_BINARY_DIR}/fmu/thermodem.fmu"
  THERMODEM_FMU3="${CMAKE_BINARY_DIR}/fmu/thermodem-fmi3.fmu")
if(THERMODEM_MPI)  # the sweep tests under mpirun
  target_compile_definitions(thermodem_tests PRIVATE THERMODEM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# ctest runs two tests at once (one per core); each runs its engine on one thread unless the
# test itself asks for more (the thread-determinism tests), so the cores are not oversubscribed.
catch_discover_tests(thermodem_tests PROPERTIES TIMEOUT 900
  ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
