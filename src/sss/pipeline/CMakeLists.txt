# The run as a library call (sss-slam run is a thin shell over it), and the run's config file.
sss_add_library(pipeline
  SOURCES canonical_scratch.cc run.cc run_config.cc run_folder.cc simulation_folder.cc
  DEPS sss::input sss::io sss::geo sss::gis sss::image sss::match sss::mosaic sss::sim sss::slam sss::viz
       nlohmann_json::nlohmann_json yaml-cpp fmt::fmt)
