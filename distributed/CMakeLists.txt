# SPDX-License-Identifier: BSD-3-Clause
# Runs dealt out over MPI ranks (docs/scaling.md): built with Open MPI when it is found and
# SUBSIM_MPI is on; otherwise a single rank.
add_library(subsim_distributed distributed.cc)
add_library(subsim::distributed ALIAS subsim_distributed)
target_include_directories(subsim_distributed PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(subsim_distributed PRIVATE subsim::warnings)
if(SUBSIM_WITH_MPI)
  target_compile_definitions(subsim_distributed PRIVATE SUBSIM_WITH_MPI)
  target_link_libraries(subsim_distributed PRIVATE MPI::MPI_CXX)
endif()
