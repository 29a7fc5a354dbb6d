# The engine (no files, no YAML, no FMI) and, apart from it, the scenario reader.
file(GLOB_RECURSE DEM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bonds/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/integrator/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/thermal/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/probes/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/builder/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/virtual_tests/*.cpp)
add_library(dem STATIC ${DEM_SOURCES})
target_include_directories(dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE CGAL::CGAL)
target_compile_definitions(dem PUBLIC THERMODEM_VERSION="${PROJECT_VERSION}")

file(GLOB SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario/*.cpp)
add_library(dem_scenario STATIC ${SCENARIO_SOURCES})
target_link_libraries(dem_scenario PUBLIC dem PRIVATE yaml-cpp)
