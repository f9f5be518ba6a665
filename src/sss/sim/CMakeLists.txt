sss_add_library(sim
  SOURCES fixes.cc imaging.cc noise_field.cc options.cc oracle.cc presets.cc seabed.cc
          sim_config.cc simulator.cc vehicle.cc
  DEPS sss::core spdlog::spdlog fmt::fmt yaml-cpp)
