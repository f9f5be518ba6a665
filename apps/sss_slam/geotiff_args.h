#pragma once
// How the commands that write mosaics compress their GeoTIFFs (sss::io::GeoTiffOptions), as
// command-line flags, shared by run and mosaic.

#include <CLI/CLI.hpp>

#include "sss/io/geotiff.h"

namespace sss::app {

// Registers --tif-min-saving on `app`.
void AddGeoTiffOptions(CLI::App& app, io::GeoTiffOptions& options);

}  // namespace sss::app
