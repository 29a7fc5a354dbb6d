# The Python module `thermodem` (docs/python.md), pybind11 over the Stepper and the driver, for
# Debian's /usr/bin/python3 (the python3 first on PATH may be another build, without Debian's
# numpy). Built as build/python/thermodem.<abi>.so: PYTHONPATH=build/python /usr/bin/python3.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module thermodem is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "pybind11 not found: tools/install-deps.sh installs pybind11-dev and python3-dev; "
                      "or configure with -DTHERMODEM_PYTHON=OFF to build without the Python module")
endif()
set(THERMODEM_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the Python of the module and its tests")

# NO_EXTRAS: no link-time optimisation, so the engine's objects are linked as the driver's are.
pybind11_add_module(thermodem_python MODULE NO_EXTRAS thermodem_module.cpp module_support.cpp)
set_target_properties(thermodem_python PROPERTIES
  OUTPUT_NAME thermodem
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(thermodem_python PRIVATE thermodem_driver)

# Installed where that Python looks: Debian's dist-packages under /usr/local or /usr, else
# lib/pythonX.Y/site-packages under the prefix (put it on PYTHONPATH).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_python_dir lib/python3/dist-packages)
elseif(CMAKE_INSTALL_PREFIX STREQUAL "/usr/local" AND EXISTS /usr/lib/python3/dist-packages)
  set(_python_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
else()
  set(_python_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
endif()
set(THERMODEM_PYTHON_INSTALL_DIR ${_python_dir} CACHE STRING "where `cmake --install` puts the module (relative: under the prefix)")
install(TARGETS thermodem_python LIBRARY DESTINATION ${THERMODEM_PYTHON_INSTALL_DIR})
