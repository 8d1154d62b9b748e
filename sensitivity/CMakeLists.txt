# SPDX-License-Identifier: BSD-3-Clause
add_library(subsim_sensitivity metrics.cc sampling.cc sensitivity.cc report.cc config.cc predict.cc predict_report.cc)
add_library(subsim::sensitivity ALIAS subsim_sensitivity)
target_include_directories(subsim_sensitivity PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
find_package(Threads REQUIRED)
target_link_libraries(subsim_sensitivity PUBLIC subsim::io Threads::Threads
                                         PRIVATE subsim::reports subsim::distributed Ceres::ceres Boost::boost subsim::warnings)
