# The engine as an installed CMake package: `find_package(thermodem)` gives
#   thermodem::engine        libdem (no files, no YAML, no FMI); carries -ffp-contract=off
#   thermodem::scenario      the scenario reader (YAML)
#   thermodem::checkpoints   sample files and full-state checkpoints (HDF5, Boost.Serialization)
#   thermodem::setup         scenario -> sample, materials, engine settings
#   thermodem::atomic_write  the one atomic file write
# with the headers under include/thermodem/ (included as "thermodem/stepper/stepper.hpp", ...), and
# thermodem_FMU_DIR naming the installed FMUs. docs/embedding.md shows a program built on it.
include(CMakePackageConfigHelpers)
set(THERMODEM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/thermodem)

set(THERMODEM_PACKAGE_TARGETS dem dem_scenario dem_checkpoints dem_setup dem_atomic_write)
# Archives named for the project: libthermodem_<export name>.a (libthermodem_engine.a, ...).
foreach(target ${THERMODEM_PACKAGE_TARGETS})
  get_target_property(export_name ${target} EXPORT_NAME)
  set_target_properties(${target} PROPERTIES OUTPUT_NAME thermodem_${export_name})
endforeach()
install(TARGETS ${THERMODEM_PACKAGE_TARGETS} EXPORT thermodemTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT thermodemTargets NAMESPACE thermodem:: DESTINATION ${THERMODEM_CMAKE_DIR})
# The public headers: every header of the installed libraries (libdem/<folder>/, checkpoints/,
# setup/, as include/thermodem/<folder>/) but these, internal to one library: the bond loop's
# own, those that include a private dependency's (yaml-cpp's, HDF5's) and the tests' own.
set(THERMODEM_INTERNAL_HEADERS
    bonds/beam_evaluator.hpp bonds/bond_evaluation.hpp bonds/pass_support.hpp scenario/yaml_fields.hpp
    scenario/failure_section.hpp scenario/notch_reader.hpp scenario/schedule_reader.hpp
    scenario/thermal_reader.hpp scenario/stepper_reader.hpp scenario/key_builders.hpp
    checkpoints/hdf5_support.hpp checkpoints/hdf5_objects.hpp checkpoints/checkpoint_testing.hpp)
set(internal_patterns)
foreach(header ${THERMODEM_INTERNAL_HEADERS})
  list(APPEND internal_patterns PATTERN ${header} EXCLUDE)
endforeach()
foreach(folder libdem/ checkpoints setup)
  install(DIRECTORY ${folder} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/thermodem
          FILES_MATCHING PATTERN "*.hpp" ${internal_patterns})
endforeach()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/thermodemConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/thermodemConfig.cmake
                              INSTALL_DESTINATION ${THERMODEM_CMAKE_DIR}
)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/thermodemConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/thermodemConfig.cmake ${CMAKE_BINARY_DIR}/cmake/thermodemConfigVersion.cmake
        DESTINATION ${THERMODEM_CMAKE_DIR})
