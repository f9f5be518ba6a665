#pragma once
// Writing a mosaic as a user gets it: GeoTIFF of the intensity and the coverage (local
// transverse Mercator when the survey has a geodetic origin) and their PNG renderings.

#include <functional>
#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/io/geotiff.h"
#include "sss/mosaic/mosaic.h"

namespace sss::mosaic {

struct WrittenMosaic {
  std::string crs_description;  // "local transverse Mercator" or "no CRS"
  bool has_crs = false;
};

// One of a mosaic's files: its path and what writes it there (atomically). Tasks of a mosaic hold
// references to it: it must outlive them.
struct MosaicFileTask {
  std::string path;
  std::function<void()> write;
};

// The four files of WriteMosaicFiles as independent tasks, the longest first (the float GeoTIFF's
// DEFLATE takes about as long as the other three together); `tiff.threads`: the PNG overview's
// and the float GeoTIFF's tile compression, and `tiff` how the GeoTIFFs are compressed.
// Throws sss::InputError when the mosaic has no drawn pixel.
std::vector<MosaicFileTask> MosaicFileTasks(const std::string& base, const Mosaic& mosaic, const Survey& survey,
                                            const io::GeoTiffOptions& tiff = {});

// BASE.tif, BASE_coverage.tif, BASE.png, BASE_coverage.png (each atomically).
// `tiff.threads`: the four files written at a time, and the PNG overview's and the float
// GeoTIFF's compression threads, 0 = all cores; `tiff`: how the GeoTIFFs are compressed.
WrittenMosaic WriteMosaicFiles(const std::string& base, const Mosaic& mosaic, const Survey& survey,
                               const io::GeoTiffOptions& tiff = {.threads = 0});

}  // namespace sss::mosaic
