# SPDX-License-Identifier: BSD-3-Clause
# Files in and out (docs/architecture.md): the strict YAML reader, the vehicle, maneuver and
# table loaders, atomic writes and report folders, provenance sidecars and table schemas, the
# trajectory CSV. yaml-cpp and nlohmann-json are its own; Boost's header-only SHA-1 is used
# privately by include path, so that no Boost target is exported.
add_library(subsim_io
  atomic_file.cc
  input.cc
  maneuver_io.cc
  map_reader.cc
  provenance.cc
  table_schema.cc
  trajectory_csv.cc
  vehicle_io.cc
  version.cc
)
add_library(subsim::io ALIAS subsim_io)
target_include_directories(subsim_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(subsim_io PUBLIC subsim::model yaml-cpp nlohmann_json::nlohmann_json PRIVATE subsim::warnings)
target_include_directories(subsim_io SYSTEM PRIVATE ${Boost_INCLUDE_DIRS})
target_compile_definitions(subsim_io PRIVATE SUBSIM_VERSION="${PROJECT_VERSION}")
