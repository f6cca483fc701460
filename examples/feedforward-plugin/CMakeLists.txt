# An rths controller plug-in, built against an installed rths:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/rths/prefix && cmake --build build
cmake_minimum_required(VERSION 3.25)
project(rths_feedforward_pi LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(rths REQUIRED)

add_library(feedforward_pi MODULE feedforward_pi_controller.cpp)
target_link_libraries(feedforward_pi PRIVATE rths::rths)
target_compile_options(feedforward_pi PRIVATE -Wall -Wextra -Wpedantic -Werror)
