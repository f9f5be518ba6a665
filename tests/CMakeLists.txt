include(GoogleTest)

# sss_add_test(name SOURCES ... DEPS ...): one GoogleTest binary, its tests registered in CTest.
function(sss_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SSS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  sss_target_settings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

sss_add_test(core_test
  SOURCES core/pose_test.cc core/sonar_test.cc core/bathymetry_test.cc core/statistics_test.cc
          core/huge_pages_test.cc
          core/lazy_zero_test.cc
  DEPS sss::core)

sss_add_test(xtf_test
  SOURCES xtf/xtf_reader_test.cc xtf/xtf_waterfall_test.cc xtf/xtf_survey_test.cc
          xtf/xtf_writer_test.cc
  DEPS sss::xtf sss::io sss::sim)

# The tests' JSF writer (jsf/jsf_test_writer.h), and the program that writes the CLI tests' JSF
# line with it at test time.
add_library(sss_jsf_test_writer STATIC jsf/jsf_test_writer.cc)
target_include_directories(sss_jsf_test_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
sss_target_settings(sss_jsf_test_writer)
add_executable(write_test_jsf jsf/write_test_jsf.cc)
target_link_libraries(write_test_jsf PRIVATE sss_jsf_test_writer)
sss_target_settings(write_test_jsf)

sss_add_test(jsf_test
  SOURCES jsf/jsf_reader_test.cc
  DEPS sss::jsf sss::xtf sss_jsf_test_writer)

sss_add_test(sim_test
  SOURCES sim/imaging_test.cc sim/vehicle_test.cc sim/simulator_test.cc sim/presets_test.cc
          sim/fixes_test.cc
  DEPS sss::sim)

sss_add_test(io_test
  SOURCES io/io_test_util.cc io/csv_test.cc io/trajectory_csv_test.cc io/survey_io_test.cc
          io/geotiff_test.cc
  DEPS sss::io sss::geo)

sss_add_test(reference_layout_test
  SOURCES io/reference_layout_test.cc
  DEPS sss::io sss::image)

sss_add_test(app_test
  SOURCES sim/sim_config_test.cc
  DEPS sss::sim)

add_test(NAME cli_end_to_end
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:sss_slam_cli>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data $<TARGET_FILE:write_test_jsf>)

sss_add_test(image_test
  SOURCES image/canonical_test.cc image/georeference_test.cc
  DEPS sss::image sss::sim)

sss_add_test(geo_test
  SOURCES geo/local_frame_test.cc
  DEPS sss::geo GDAL::GDAL)

sss_add_test(mosaic_test
  SOURCES mosaic/mosaic_test.cc
  DEPS sss::mosaic sss::sim)

sss_add_test(mosaic_presets_test
  SOURCES mosaic/mosaic_presets_test.cc
  DEPS sss::mosaic sss::sim)

sss_add_test(match_test
  SOURCES match/match_test.cc match/sift_descriptor_test.cc
  DEPS sss::match sss::sim)

sss_add_test(slam_test
  SOURCES slam/slam_test.cc
  DEPS sss::slam sss::match sss::sim)

sss_add_test(correction_through_gaps_test
  SOURCES slam/correction_through_gaps_test.cc
  DEPS sss::slam sss::xtf sss::sim sss::geo)

sss_add_test(closure_test
  SOURCES slam/closure_test.cc slam/synthetic_lawnmower.cc
  DEPS sss::slam)

sss_add_test(nadir_depth_test
  SOURCES slam/nadir_depth_test.cc
  DEPS sss::slam)

sss_add_test(pose_covariance_test
  SOURCES slam/pose_covariance_test.cc
  DEPS sss::slam)

sss_add_test(fixes_graph_test
  SOURCES slam/fixes_test.cc slam/synthetic_lawnmower.cc
  DEPS sss::slam sss::sim)

# A short libFuzzer run of the XTF and JSF readers (needs clang; scripts/setup installs it).
find_program(SSS_CLANGXX clang++)
if(SSS_CLANGXX)
  add_test(NAME fuzz_xtf_jsf_readers
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/fuzz-build 30
                   $<TARGET_FILE:write_test_jsf>)
  set_tests_properties(fuzz_xtf_jsf_readers PROPERTIES TIMEOUT 1200)
endif()
sss_add_test(eval_test
  SOURCES eval/eval_test.cc
  DEPS sss::eval sss::slam)

# report.html in headless Chromium (skipped, exit 77, only when Chromium is missing or cannot start);
# the screenshot stays in the build folder.
add_test(NAME report_browser
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/report_browser_test.sh $<TARGET_FILE:sss_slam_cli>
                 ${CMAKE_BINARY_DIR}/report_browser/report.png ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

sss_add_test(gis_test
  SOURCES gis/gis_test.cc io/io_test_util.cc
  DEPS sss::gis GDAL::GDAL)

# The Python package (tests/python, pytest with Debian's python3): the build tree's package
# against the CLI; then `cmake --install` into a fresh prefix and the package imported from there
# in a clean environment.
if(SSS_BUILD_PYTHON)
  add_test(NAME python_package
           COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${SSS_PYTHON_DIR} SSS_SLAM_CLI=$<TARGET_FILE:sss_slam_cli>
                   PYTHONDONTWRITEBYTECODE=1
                   ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python_package PROPERTIES TIMEOUT 900)
  add_test(NAME python_install
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python/install_test.sh ${CMAKE_BINARY_DIR} ${Python3_EXECUTABLE}
                   ${SSS_PYTHON_INSTALL_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/data)
endif()
