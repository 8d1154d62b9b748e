# SPDX-License-Identifier: BSD-3-Clause
# A project outside subsim that uses its installed package (tests/install/install_test.sh).
cmake_minimum_required(VERSION 3.20)
project(subsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(subsim CONFIG REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE subsim::io)
add_executable(consumer_datasets datasets_main.cc)
target_link_libraries(consumer_datasets PRIVATE subsim::datasets)
