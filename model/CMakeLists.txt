add_library(subsim_model
  atomic_file.cc
  autopilot.cc
  cvodes.cc
  dynamics.cc
  energy.cc
  input.cc
  maneuver.cc
  plot.cc
  provenance.cc
  schedule.cc
  simulator.cc
  table_schema.cc
  terms.cc
  thesis.cc
  vehicle.cc
  vehicle_io.cc
  verify.cc
  version.cc
)
add_library(subsim::model ALIAS subsim_model)
target_include_directories(subsim_model PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(subsim_model
  PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE subsim::warnings SUNDIALS::cvodes Ceres::ceres Boost::boost)
target_compile_definitions(subsim_model PRIVATE SUBSIM_VERSION="${PROJECT_VERSION}")
