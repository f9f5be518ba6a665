add_executable(sss_slam_cli main.cc cmd_canonical.cc cmd_evaluate.cc cmd_export_xtf.cc cmd_import.cc cmd_info.cc cmd_match.cc cmd_mosaic.cc cmd_preview.cc cmd_run.cc cmd_simulate.cc
                            front_end_args.cc geotiff_args.cc progress.cc survey_input.cc threads.cc validators.cc xtf_args.cc)
set_target_properties(sss_slam_cli PROPERTIES OUTPUT_NAME sss-slam)
target_link_libraries(sss_slam_cli PRIVATE sss::eval sss::geo sss::image sss::input sss::io sss::pipeline sss::report sss::match sss::mosaic sss::sim sss::slam
                                           sss::viz sss::xtf sss::jsf CLI11::CLI11
                                           yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog
                                           opencv_imgcodecs)
sss_target_settings(sss_slam_cli)
install(TARGETS sss_slam_cli RUNTIME DESTINATION bin)
