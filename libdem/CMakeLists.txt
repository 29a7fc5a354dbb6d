# The engine (no files, no YAML, no FMI) and, apart from it, the scenario reader.
file(GLOB_RECURSE DEM_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/bonds/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/integrator/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/probes/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/failure/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/stepper/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/builder/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/engine/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/virtual_tests/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/thermal/*.cpp)
# The Delaunay step is the only CGAL user; compiled apart so that CGAL's flags
# (-frounding-math) stay out of the rest of the engine.
set(DELAUNAY_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/builder/delaunay_bonds.cpp)
list(REMOVE_ITEM DEM_SOURCES ${DELAUNAY_SOURCE})
add_library(dem_delaunay OBJECT ${DELAUNAY_SOURCE})
target_include_directories(dem_delaunay PRIVATE ${THERMODEM_INCLUDE_DIR})
target_link_libraries(dem_delaunay PRIVATE Eigen3::Eigen CGAL::CGAL)

# dem holds the Delaunay step's objects, and needs CGAL's libraries (GMP, MPFR) only where it
# is linked (LINK_ONLY: none of CGAL's flags reach dem's or its users' sources).
add_library(dem STATIC ${DEM_SOURCES} $<TARGET_OBJECTS:dem_delaunay>)
set_target_properties(dem PROPERTIES EXPORT_NAME engine)
# Headers: "thermodem/core/types.hpp", from the build tree's include/ (the top-level
# CMakeLists.txt) or, installed, from include/.
target_include_directories(dem PUBLIC $<BUILD_INTERFACE:${THERMODEM_INCLUDE_DIR}>
                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX INTERFACE $<LINK_ONLY:CGAL::CGAL>)
target_compile_definitions(dem PUBLIC THERMODEM_VERSION="${PROJECT_VERSION}")
# The inline beam law and ramp give the engine's bits only without contraction: the flags go
# with the target to every program that includes them.
target_compile_options(dem INTERFACE ${THERMODEM_DETERMINISM_FLAGS})

file(GLOB SCENARIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenario/*.cpp)
add_library(dem_scenario STATIC ${SCENARIO_SOURCES})
set_target_properties(dem_scenario PROPERTIES EXPORT_NAME scenario)
target_link_libraries(dem_scenario PUBLIC dem PRIVATE yaml-cpp)

# The bond loop (its pass and its scalar reference) and the predict loop vectorise sqrt only
# without errno (results are the same IEEE roots); the report of what they vectorised:
# -DTHERMODEM_VECTOR_REPORT=ON.
set(VECTOR_LOOP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bonds/bond_pass.cpp ${CMAKE_CURRENT_SOURCE_DIR}/bonds/two_pass.cpp
                        ${CMAKE_CURRENT_SOURCE_DIR}/bonds/bond_loop.cpp
                        ${CMAKE_CURRENT_SOURCE_DIR}/failure/softening_openings.cpp
                        ${CMAKE_CURRENT_SOURCE_DIR}/integrator/integrator.cpp)
set_source_files_properties(${VECTOR_LOOP_SOURCES} PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
option(THERMODEM_VECTOR_REPORT "print the vectoriser's report for the bond and predict loops" OFF)
if(THERMODEM_VECTOR_REPORT)
  set_property(SOURCE ${VECTOR_LOOP_SOURCES} APPEND PROPERTY COMPILE_OPTIONS
               "-fopt-info-vec-optimized" "-fopt-info-vec-missed")
endif()
