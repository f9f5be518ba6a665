# libtiff and libdeflate (both GDAL's own dependencies) write the GeoTIFFs' compressed tiles
# (geotiff.cc); GDAL adds their georeference.
find_package(TIFF REQUIRED)
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h REQUIRED)
find_library(LIBDEFLATE_LIBRARY deflate REQUIRED)
sss_add_library(io
  SOURCES atomic_file.cc csv.cc trajectory_csv.cc correspondences_csv.cc gdal_util.cc geotiff.cc matches_csv.cc reference_layout.cc
          survey_io.cc fixes_csv.cc image_file.cc
  DEPS sss::core sss::geo opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt
       GDAL::GDAL TIFF::TIFF ${LIBDEFLATE_LIBRARY})
target_include_directories(sss_io PRIVATE ${LIBDEFLATE_INCLUDE_DIR})
