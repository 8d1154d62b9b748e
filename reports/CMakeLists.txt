# SPDX-License-Identifier: BSD-3-Clause
# What a person reads (docs/architecture.md): gnuplot scripts and the quoting that keeps names
# data, gnuplot run as a child process, the thesis-comparison report.
add_library(subsim_reports plot.cc process.cc thesis.cc)
add_library(subsim::reports ALIAS subsim_reports)
target_include_directories(subsim_reports PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(subsim_reports PUBLIC subsim::io PRIVATE subsim::warnings)
