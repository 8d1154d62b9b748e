# SPDX-License-Identifier: BSD-3-Clause
# The physics (docs/architecture.md): the vehicle and its coefficient table, the force parts, the
# dynamics and the simulator. It reads and writes no file format and links Eigen only; the
# Ceres Jet header is used only where a consumer instantiates the model on Jets.
add_library(subsim_model
  autopilot.cc
  crossflow.cc
  dynamics.cc
  energy.cc
  maneuver.cc
  schedule.cc
  simulator.cc
  terms.cc
  vehicle.cc
  vector_math.cc
)
add_library(subsim::model ALIAS subsim_model)
target_include_directories(subsim_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(subsim_model PUBLIC Eigen3::Eigen PRIVATE subsim::warnings)
