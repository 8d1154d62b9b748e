# SPDX-License-Identifier: BSD-3-Clause
# The second integrator and the verification of the first: SUNDIALS CVODES (with its forward
# sensitivities) and `subsim verify` (RK4 against CVODES, derivatives three ways, invariants).
add_library(subsim_verification cvodes.cc verify.cc)
add_library(subsim::verification ALIAS subsim_verification)
target_include_directories(subsim_verification PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(subsim_verification PUBLIC subsim::io PRIVATE subsim::reports SUNDIALS::cvodes Ceres::ceres subsim::warnings)
