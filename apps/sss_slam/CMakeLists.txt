# The config-file mapping (YAML -> options structs), shared by the CLI and its tests.
add_library(sss_app_config STATIC sim_config.cc)
target_include_directories(sss_app_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss_app_config PUBLIC sss::sim yaml-cpp fmt::fmt)
sss_target_settings(sss_app_config)

add_executable(sss_slam_cli main.cc closures_csv.cc cmd_canonical.cc cmd_evaluate.cc cmd_export_xtf.cc cmd_import.cc cmd_info.cc cmd_match.cc cmd_mosaic.cc cmd_preview.cc cmd_run.cc cmd_simulate.cc
                            evaluation_report.cc front_end_args.cc mosaic_output.cc progress.cc recording.cc run_config.cc survey_input.cc validators.cc xtf_args.cc)
set_target_properties(sss_slam_cli PROPERTIES OUTPUT_NAME sss-slam)
target_link_libraries(sss_slam_cli PRIVATE sss_app_config sss::eval sss::geo sss::image sss::io sss::match sss::mosaic sss::sim sss::slam
                                           sss::viz sss::xtf sss::jsf CLI11::CLI11
                                           yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog
                                           opencv_imgcodecs)
sss_target_settings(sss_slam_cli)

# Plotly.js for evaluate's report.html: scripts/setup installs it from the npm registry into
# third_party/npm (git-ignored). The path is compiled in; at run time --plotly FILE or the
# SSS_PLOTLY_JS environment variable override it.
set(SSS_PLOTLY_JS "${PROJECT_SOURCE_DIR}/third_party/npm/node_modules/plotly.js-dist-min/plotly.min.js"
    CACHE FILEPATH "plotly.min.js embedded by sss-slam evaluate in report.html")
if(NOT EXISTS "${SSS_PLOTLY_JS}")
  message(STATUS "plotly.min.js not found at ${SSS_PLOTLY_JS}: run scripts/setup, or evaluate writes no report.html")
endif()
# Leaflet (the report's mosaic viewer), installed by scripts/setup like Plotly.js; SSS_LEAFLET_DIR
# (the folder holding leaflet.js and leaflet.css) overrides it at run time.
set(SSS_LEAFLET_DIR "${PROJECT_SOURCE_DIR}/third_party/npm/node_modules/leaflet/dist"
    CACHE PATH "folder of leaflet.js and leaflet.css embedded by sss-slam evaluate in report.html")
set_source_files_properties(evaluation_report.cc PROPERTIES COMPILE_DEFINITIONS
                            "SSS_PLOTLY_JS_DEFAULT=\"${SSS_PLOTLY_JS}\";SSS_LEAFLET_DIR_DEFAULT=\"${SSS_LEAFLET_DIR}\"")
