# A program outside the thermodem tree, built against the installed package:
#   cmake --install build --prefix $HOME/opt/thermodem
#   cmake -S examples/embedding -B build-embedding -DCMAKE_PREFIX_PATH=$HOME/opt/thermodem
#   cmake --build build-embedding && build-embedding/free_expansion scenarios/validation/free_expansion.yaml
cmake_minimum_required(VERSION 3.18)
project(thermodem_embedding LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(thermodem 0.1 REQUIRED)
add_executable(free_expansion free_expansion.cpp)
# The targets bring the include folder, the dependencies and the determinism flags.
target_link_libraries(free_expansion PRIVATE thermodem::setup thermodem::engine)
