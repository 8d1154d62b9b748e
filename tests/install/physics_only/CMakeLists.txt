# SPDX-License-Identifier: BSD-3-Clause
# A consumer of the physics alone (subsim::model): configured with yaml-cpp, nlohmann-json, Ceres,
# SUNDIALS, Boost and Threads made unfindable (CMAKE_DISABLE_FIND_PACKAGE_*), so that it proves
# the model needs Eigen only (tests/install/install_test.sh).
cmake_minimum_required(VERSION 3.20)
project(subsim_physics_only LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(subsim CONFIG REQUIRED COMPONENTS model)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE subsim::model)
