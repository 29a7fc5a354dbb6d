# File encodings of engine state: sample files (HDF5) and full-state checkpoints (HDF5 files,
# Boost.Serialization buffers).
file(GLOB CHECKPOINT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dem_checkpoints STATIC ${CHECKPOINT_SOURCES})
target_include_directories(dem_checkpoints PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dem_checkpoints PUBLIC dem PRIVATE hdf5::hdf5 Boost::serialization)
