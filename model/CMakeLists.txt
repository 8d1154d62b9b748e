# SPDX-License-Identifier: BSD-3-Clause
# The physics (docs/architecture.md): the vehicle and its coefficient table, the force parts, the
# dynamics and the simulator. It reads and writes no file format and links Eigen only. The Jet
# widths the toolkit runs are compiled once here (model/jets.h) from Ceres's header-only
# ceres/jet.h, found by include path: no Ceres library is linked or exported, and a consumer
# needs Ceres's headers only to include model/jets.h.
add_library(subsim_model
  autopilot.cc
  crossflow.cc
  dynamics.cc
  energy.cc
  jets_1.cc
  jets_4.cc
  jets_8.cc
  jets_12.cc
  maneuver.cc
  race_eom.cc
  schedule.cc
  simulator.cc
  terms.cc
  vehicle.cc
  vector_math.cc
)
add_library(subsim::model ALIAS subsim_model)
target_include_directories(subsim_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(subsim_model PUBLIC Eigen3::Eigen PRIVATE subsim::warnings)
get_target_property(_ceres_includes Ceres::ceres INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(subsim_model SYSTEM PRIVATE ${_ceres_includes})
