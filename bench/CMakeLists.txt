find_package(benchmark REQUIRED)

add_executable(bench_simulate bench_simulate.cc)
sss_target_settings(bench_simulate)

add_executable(bench_imaging bench_imaging.cc)
target_link_libraries(bench_imaging PRIVATE sss::sim benchmark::benchmark)
sss_target_settings(bench_imaging)

add_executable(bench_front_end bench_front_end.cc)
target_link_libraries(bench_front_end PRIVATE sss::io sss::image sss::mosaic nlohmann_json::nlohmann_json)
sss_target_settings(bench_front_end)

add_executable(bench_match bench_match.cc)
target_link_libraries(bench_match PRIVATE sss::io sss::match)
sss_target_settings(bench_match)

add_executable(bench_descriptors bench_descriptors.cc)
target_link_libraries(bench_descriptors PRIVATE sss::io sss::match opencv_features2d)
sss_target_settings(bench_descriptors)

add_executable(bench_slam bench_slam.cc)
target_link_libraries(bench_slam PRIVATE nlohmann_json::nlohmann_json)
sss_target_settings(bench_slam)

add_executable(bench_xtf_read bench_xtf_read.cc)
target_link_libraries(bench_xtf_read PRIVATE sss::xtf sss::sim sss::input)
sss_target_settings(bench_xtf_read)

add_executable(bench_closures bench_closures.cc)
target_link_libraries(bench_closures PRIVATE nlohmann_json::nlohmann_json)
sss_target_settings(bench_closures)

add_executable(bench_fixes bench_fixes.cc)
target_link_libraries(bench_fixes PRIVATE sss::io nlohmann_json::nlohmann_json)
sss_target_settings(bench_fixes)

add_executable(bench_export_steps bench_export_steps.cc)
target_link_libraries(bench_export_steps PRIVATE sss::slam sss::xtf sss::sim sss::geo)
sss_target_settings(bench_export_steps)

add_executable(bench_stages bench_stages.cc)
target_link_libraries(bench_stages PRIVATE sss::io sss::match sss::mosaic)
sss_target_settings(bench_stages)
