# The evaluation report (report.html) of a run folder.
sss_add_library(report
  SOURCES evaluation_report.cc
  DEPS sss::eval sss::io sss::mosaic sss::slam nlohmann_json::nlohmann_json fmt::fmt opencv_imgcodecs opencv_imgproc)

# Plotly.js for the evaluation report.html: scripts/setup installs it from the npm registry into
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
target_compile_definitions(sss_report PRIVATE
                           "SSS_PLOTLY_JS_DEFAULT=\"${SSS_PLOTLY_JS}\"" "SSS_LEAFLET_DIR_DEFAULT=\"${SSS_LEAFLET_DIR}\"")
