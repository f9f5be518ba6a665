# GIS-ready outputs of a run (GeoJSON, GeoPackage). Above slam: it draws slam::LoopClosures.
sss_add_library(gis
  SOURCES layers.cc geojson.cc geopackage.cc
  DEPS sss::core sss::geo sss::io sss::slam nlohmann_json::nlohmann_json GDAL::GDAL fmt::fmt)
