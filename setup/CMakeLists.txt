# Scenario -> sample (built or loaded, inclusions placed) and the one factory of engines and
# steppers (stepper_factory.*) every front end uses: the driver (tools/), the FMU
# (fmi_wrapper/), the Python module. Above the checkpoints (it loads sample files and restores
# checkpoints), below the front ends; its headers are included as "thermodem/setup/..." (the
# build tree's include/thermodem/setup links here).
add_library(dem_setup STATIC scenario_setup.cpp sample_cache.cpp stepper_factory.cpp)
set_target_properties(dem_setup PROPERTIES EXPORT_NAME setup)
target_link_libraries(dem_setup PUBLIC dem dem_scenario dem_checkpoints)
