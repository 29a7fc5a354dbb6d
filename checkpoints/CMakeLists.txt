# File encodings of engine state: sample files (HDF5) and full-state checkpoints (HDF5 files,
# Boost.Serialization buffers).
# The one atomic write (atomic_write.hpp), on its own: it needs only the standard library, so
# the FMU importer (fmi_wrapper/master), which knows nothing of the engine, writes through it too.
add_library(dem_atomic_write STATIC ${CMAKE_CURRENT_SOURCE_DIR}/atomic_write.cpp)
set_target_properties(dem_atomic_write PROPERTIES EXPORT_NAME atomic_write)
# Included as "thermodem/checkpoints/...", as the engine's headers are (libdem/CMakeLists.txt).
target_include_directories(dem_atomic_write PUBLIC $<BUILD_INTERFACE:${THERMODEM_INCLUDE_DIR}>
                                                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
file(GLOB CHECKPOINT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM CHECKPOINT_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/atomic_write.cpp)
add_library(dem_checkpoints STATIC ${CHECKPOINT_SOURCES})
set_target_properties(dem_checkpoints PROPERTIES EXPORT_NAME checkpoints)
target_link_libraries(dem_checkpoints PUBLIC dem dem_atomic_write PRIVATE hdf5::hdf5 Boost::serialization)
