#pragma once
// Writing a mosaic as a user gets it: GeoTIFF of the intensity and the coverage (local
// transverse Mercator when the survey has a geodetic origin) and their PNG renderings.

#include <string>

#include "sss/core/survey.h"
#include "sss/mosaic/mosaic.h"

namespace sss::mosaic {

struct WrittenMosaic {
  std::string crs_description;  // "local transverse Mercator" or "no CRS"
  bool has_crs = false;
};

// BASE.tif, BASE_coverage.tif, BASE.png, BASE_coverage.png (each atomically).
// `threads`: the four files written at a time, and the PNG overview's; 0 = all cores.
WrittenMosaic WriteMosaicFiles(const std::string& base, const Mosaic& mosaic, const Survey& survey, int threads = 0);

}  // namespace sss::mosaic
