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

// WriteMosaicFiles' four files for a mosaic drawn band by band (DrawMosaicInBands), never in
// memory whole: each band goes to the two GeoTIFFs (GeoTiffWriter) and the two overviews as soon
// as it is drawn; the PNGs are written from the overviews at the end. The files are the ones
// WriteMosaicFiles writes for BuildMosaic's mosaic, byte for byte. Returns the mosaic without
// its pixels (the grid and the consistency layers, for MeasureConsistency). `band_drawn(rows
// done, rows)`, when given, is called after each band (progress; it may throw to stop, and then
// no file is left). `tiff.threads`: the float GeoTIFF's compression and the overviews, 0 = all
// cores. Throws sss::InputError when the mosaic has no drawn pixel (before any file is made).
struct StreamedMosaic {
  WrittenMosaic written;
  Mosaic mosaic;  // intensity and coverage empty
};
StreamedMosaic StreamMosaicFiles(const std::string& base, const SwathSource& swaths,
                                 const std::vector<image::SwathGeoreference>& georeferences,
                                 const MosaicOptions& options, const Survey& survey,
                                 const io::GeoTiffOptions& tiff = {.threads = 0},
                                 const std::function<void(int rows_done, int rows)>& band_drawn = {});

}  // namespace sss::mosaic
