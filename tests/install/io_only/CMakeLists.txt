# SPDX-License-Identifier: BSD-3-Clause
# A consumer of subsim::io (the physics and its files) alone: configured with Ceres, SUNDIALS,
# Boost and Threads made unfindable (CMAKE_DISABLE_FIND_PACKAGE_*), so that it proves it needs
# none of them.
cmake_minimum_required(VERSION 3.20)
project(subsim_io_only LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(subsim CONFIG REQUIRED COMPONENTS io)
add_executable(consumer ../consumer/main.cc)
target_link_libraries(consumer PRIVATE subsim::io)
