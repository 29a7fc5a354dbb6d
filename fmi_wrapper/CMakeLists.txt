# The FMU (FMI 2.0 and 3.0 Co-Simulation over dem::Stepper) and the master library.
#
#   thermodem_fmu      the shared library both FMUs carry (binaries/<platform>/thermodem.so);
#                      exports the fmi2*/fmi3* functions only (fmu/exports.map)
#   thermodem_fmu_gen  writes modelDescription.xml (FMI 2, FMI 3) and documentation/index.html
#                      from the one variable table, at build time
#   thermodem_fmu_pack packs the bundled sample (resources/sample.h5) at build time
#   fmu                ${CMAKE_BINARY_DIR}/fmu/thermodem.fmu and thermodem-fmi3.fmu
#   fmi_master         loads any Co-Simulation FMU (unzip, modelDescription, dlopen); used by
#                      `thermodem cosim` and the FMI tests
add_library(thermodem_fmu_table STATIC fmu/variables.cpp)
target_include_directories(thermodem_fmu_table PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The engine's FNV-1a (the instantiation token) and the stepper settings' starts and ranges.
target_link_libraries(thermodem_fmu_table PRIVATE dem)
target_compile_definitions(thermodem_fmu_table PUBLIC THERMODEM_VERSION="${PROJECT_VERSION}")

# An FMU state as a value and its serialized form: the FMU's, and tools' that read a state.
add_library(thermodem_fmu_state STATIC fmu/snapshot.cpp)
target_include_directories(thermodem_fmu_state PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(thermodem_fmu_state PUBLIC dem_checkpoints dem)

# THERMODEM_FMU=OFF: none of the below, and neither libzip nor pugixml is needed (the driver
# then has no `cosim` command).
if(NOT THERMODEM_FMU)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)

add_executable(thermodem_fmu_gen generator/generate.cpp)
target_link_libraries(thermodem_fmu_gen PRIVATE thermodem_fmu_table)

add_library(thermodem_fmu SHARED fmu/instance.cpp fmu/instance_values.cpp fmu/instance_states.cpp fmu/outputs.cpp fmu/resources.cpp fmu/fmi2_api.cpp fmu/fmi3_api.cpp)
target_link_libraries(thermodem_fmu PRIVATE thermodem_fmu_state thermodem_fmu_table dem_setup
                      dem_checkpoints dem_scenario dem)
set_target_properties(thermodem_fmu PROPERTIES
  PREFIX "" OUTPUT_NAME thermodem
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fmu/lib
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(thermodem_fmu PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/fmu/exports.map -Wl,--exclude-libs,ALL)
# A sanitized library leaves the sanitizer runtime's symbols to the executable that loads it.
if(NOT THERMODEM_SANITIZE)
  target_link_options(thermodem_fmu PRIVATE -Wl,--no-undefined)
endif()
set_property(TARGET thermodem_fmu APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fmu/exports.map)

# The two archives. Each stage folder is the FMU's tree; cmake -E tar zips it.
set(FMU_DIR ${CMAKE_BINARY_DIR}/fmu)
set(FMU_SAMPLE ${FMU_DIR}/resources/sample.h5)
# The bundled sample, packed through the scenario setup without the driver (the sample
# `thermodem pack --elements 2000 --side 1.2866e-3 --seed 1` writes).
add_executable(thermodem_fmu_pack generator/pack_sample.cpp)
target_link_libraries(thermodem_fmu_pack PRIVATE dem_setup dem_checkpoints dem_scenario dem)
add_custom_command(OUTPUT ${FMU_SAMPLE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${FMU_DIR}/resources
  COMMAND $<TARGET_FILE:thermodem_fmu_pack> 2000 1.2866e-3 1 ${FMU_SAMPLE}
  DEPENDS thermodem_fmu_pack
  COMMENT "Packing the FMU's 2,000-element sample (resources/sample.h5)")

set(FMU_ARCHIVES)
foreach(version 2 3)
  if(version EQUAL 2)
    set(platform linux64)
    set(archive ${FMU_DIR}/thermodem.fmu)
  else()
    set(platform x86_64-linux)
    set(archive ${FMU_DIR}/thermodem-fmi3.fmu)
  endif()
  set(stage ${FMU_DIR}/stage-fmi${version})
  add_custom_command(OUTPUT ${archive}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/binaries/${platform} ${stage}/resources ${stage}/documentation
    COMMAND $<TARGET_FILE:thermodem_fmu_gen> fmi${version} ${stage}/modelDescription.xml
    COMMAND $<TARGET_FILE:thermodem_fmu_gen> doc ${stage}/documentation/index.html
    COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:thermodem_fmu> ${stage}/binaries/${platform}/thermodem.so
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/resources/scenario.yaml ${FMU_SAMPLE} ${stage}/resources/
    COMMAND ${CMAKE_COMMAND} -E rm -f ${archive}
    COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${archive} --format=zip
            modelDescription.xml binaries resources documentation
    DEPENDS thermodem_fmu thermodem_fmu_gen ${FMU_SAMPLE} ${CMAKE_CURRENT_SOURCE_DIR}/resources/scenario.yaml
    COMMENT "FMI ${version}.0 archive ${archive}")
  list(APPEND FMU_ARCHIVES ${archive})
endforeach()
add_custom_target(fmu ALL DEPENDS ${FMU_ARCHIVES})
install(FILES ${FMU_ARCHIVES} DESTINATION ${CMAKE_INSTALL_DATADIR}/thermodem/fmu)

add_library(fmi_master STATIC master/fmu_archive.cpp master/model_description.cpp master/fmu.cpp master/cosim.cpp)
target_include_directories(fmi_master PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fmi_master PUBLIC PkgConfig::LIBZIP PkgConfig::PUGIXML ${CMAKE_DL_LIBS} PRIVATE dem_atomic_write)
# fmi2Status and fmi3Status share their numbers (0 OK ... 4 Fatal); the loader's
# `version == 2 ? fmi2Call() : fmi3Call()` mixes the two enums on purpose.
set_source_files_properties(master/fmu.cpp PROPERTIES COMPILE_OPTIONS -Wno-enum-compare)

# Timing of doStep and SerializeFMUstate through dlopen (a benchmark, not a test).
add_executable(thermodem_fmu_bench bench/fmu_bench.cpp)
target_link_libraries(thermodem_fmu_bench PRIVATE fmi_master)
# A cooling through the FMU against the direct run: iterations, wall time, damage, E_M and the
# outputs' distance from the relaxed ones (a study, not a test).
add_executable(thermodem_cosim_study bench/cosim_study.cpp)
target_link_libraries(thermodem_cosim_study PRIVATE fmi_master thermodem_fmu_state dem_setup dem_checkpoints
                      dem_scenario dem)
