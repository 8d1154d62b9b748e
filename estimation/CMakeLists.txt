# SPDX-License-Identifier: BSD-3-Clause
# Vehicles from their geometry (`subsim estimate`, docs/estimation.md): the geometry file and the
# semi-empirical methods that turn it into a vehicle file.
add_library(subsim_estimation geometry.cc estimate.cc bseries.cc)
add_library(subsim::estimation ALIAS subsim_estimation)
target_include_directories(subsim_estimation PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(subsim_estimation PUBLIC subsim::io PRIVATE subsim::warnings)
