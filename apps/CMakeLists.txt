add_executable(subsim subsim.cc)
target_link_libraries(subsim PRIVATE subsim::model subsim::fitting subsim::sensitivity subsim::datasets Boost::program_options Ceres::ceres
                                     nlohmann_json::nlohmann_json subsim::warnings)
