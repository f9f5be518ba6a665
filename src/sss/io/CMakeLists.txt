sss_add_library(io
  SOURCES atomic_file.cc csv.cc trajectory_csv.cc correspondences_csv.cc gdal_util.cc geotiff.cc matches_csv.cc reference_layout.cc
          survey_io.cc fixes_csv.cc image_file.cc
  DEPS sss::core sss::geo opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt
       GDAL::GDAL)
