# Scenario -> sample (built or loaded, inclusions placed), materials, engine and stepper
# settings: the one setup both front ends use (the driver, tools/, and the FMU, fmi_wrapper/).
# Above the checkpoints (it loads sample files), below both front ends; its headers are
# included as "thermodem/setup/..." (the build tree's include/thermodem/setup links here).
add_library(dem_setup STATIC scenario_setup.cpp)
set_target_properties(dem_setup PROPERTIES EXPORT_NAME setup)
target_link_libraries(dem_setup PUBLIC dem dem_scenario dem_checkpoints)
