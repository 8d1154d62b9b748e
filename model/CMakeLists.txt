# SPDX-License-Identifier: BSD-3-Clause
add_library(subsim_model
  atomic_file.cc
  autopilot.cc
  dynamics.cc
  energy.cc
  input.cc
  maneuver.cc
  plot.cc
  process.cc
  provenance.cc
  schedule.cc
  simulator.cc
  table_schema.cc
  terms.cc
  thesis.cc
  vehicle.cc
  vehicle_io.cc
  vector_math.cc
  version.cc
)
add_library(subsim::model ALIAS subsim_model)
target_include_directories(subsim_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# The model needs only Eigen, yaml-cpp and nlohmann-json: a consumer of subsim::model alone does
# not need Ceres (its Jet header only where the consumer uses Jets), SUNDIALS or Boost (whose
# header-only SHA-1 it uses privately, by include path, so that no Boost target is exported).
target_link_libraries(subsim_model
  PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE subsim::warnings)
target_include_directories(subsim_model SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_compile_definitions(subsim_model PRIVATE SUBSIM_VERSION="${PROJECT_VERSION}")
