# The static solver: the beams' tangent stiffness, CHOLMOD or CG, and the static
# stage runners. Its own target above the engine, so that the engine and its installed package
# need no SuiteSparse; the driver links it.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
file(GLOB STATIC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dem_static STATIC ${STATIC_SOURCES})
target_include_directories(dem_static PUBLIC ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(dem_static PUBLIC dem ${CHOLMOD_LIBRARY} ${SUITESPARSE_CONFIG_LIBRARY})
