find_package(benchmark REQUIRED)

add_executable(bench_simulate bench_simulate.cc)
sss_target_settings(bench_simulate)

add_executable(bench_imaging bench_imaging.cc)
target_link_libraries(bench_imaging PRIVATE sss::sim benchmark::benchmark)
sss_target_settings(bench_imaging)
