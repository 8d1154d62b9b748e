add_library(subsim_fitting fit.cc fit_studies.cc fit_config.cc measurements.cc sensors.cc)
add_library(subsim::fitting ALIAS subsim_fitting)
target_include_directories(subsim_fitting PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(subsim_fitting PUBLIC subsim::model nlohmann_json::nlohmann_json PRIVATE Ceres::ceres Boost::boost subsim::warnings)
