#pragma once
// Single-band GeoTIFF rasters (GDAL): north-up grids in the survey's world frame, e.g. mosaics.
// See docs/formats.md "GeoTIFF rasters".

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

namespace sss::io {

// Georeference of a north-up raster in the world frame: the top-left corner of pixel (0, 0) is
// at (north_max_m, east_min_m); pixels are cell_size_m square; row r runs south, column c east.
// So the centre of pixel (r, c) is at north = north_max_m - (r + 0.5) * cell_size_m,
// east = east_min_m + (c + 0.5) * cell_size_m. In CRS coordinates (x = easting = world y,
// y = northing = world x) the GDAL geotransform is
// [east_min_m, cell_size_m, 0, north_max_m, 0, -cell_size_m].
struct RasterGeoreference {
  double north_max_m = 0.0;  // world x (northing) of the raster's top edge, m
  double east_min_m = 0.0;   // world y (easting) of the raster's left edge, m
  double cell_size_m = 1.0;  // pixel side, m
  std::string crs_wkt;       // CRS as WKT (sss::geo::LocalFrame::CrsWkt()); empty = no CRS
};

// How WriteGeoTiff compresses its 256 x 256 tiles (DEFLATE, libdeflate level 1).
struct GeoTiffOptions {
  int threads = 1;  // workers compressing tiles, 0 = all cores (the file is the same for any number)
  // A tile whose DEFLATE shrinks 8 KiB of its rows (spread over the tile) by less than this
  // fraction is stored instead, in DEFLATE's uncompressed blocks (still a DEFLATE tile to any
  // reader). Sonar speckle in float32 barely compresses: `paper`'s mosaic tiles with data shrink
  // by 10-15 %, and compressing them took 0.32 of the float mosaic's 0.34 s of DEFLATE
  // (docs/formats.md, "GeoTIFF rasters"). 0 = compress every tile; fraction, 1.
  double min_deflate_saving = 0.12;

  std::string Check() const;  // empty when valid, else what is wrong
};

// Writes `image` (1 channel, CV_8U, CV_16U or CV_32F, non-empty) as a tiled (256 x 256),
// DEFLATE-compressed GeoTIFF at `path`, atomically (temporary sibling + rename), compressed as
// `options` says. `nodata` (may be NaN for float rasters) marks pixels without data. Throws
// std::invalid_argument for an unsupported image, a non-finite / non-positive georeference or
// invalid options, sss::InputError naming `path` when it cannot be written (missing directory,
// invalid CRS, ...). (The tiles are compressed by libdeflate and written by libtiff, GDAL then
// adds the georeference: GDAL's own NUM_THREADS crashes now and then in Debian 12's GDAL 3.6.2 —
// a segfault in the CLI test, a crasher fixed in GDAL 3.6.4/3.7, OSGeo/gdal#7963.)
void WriteGeoTiff(const std::filesystem::path& path, const cv::Mat& image, const RasterGeoreference& georef,
                  std::optional<double> nodata = std::nullopt, const GeoTiffOptions& options = {});

// The same file written band by band of rows, for rasters not in memory whole (e.g. a mosaic
// drawn in bands): the rows come in order, any number at a time; Finish() after the last one
// adds the georeference and renames the file into place (atomically, as WriteGeoTiff). Destroyed
// without Finish (an error on the way), it leaves no file. Memory: one row of 256 x 256 tiles
// while it is incomplete, and the compressed tiles of one band of rows. Throws as WriteGeoTiff
// (the CRS is checked, and the file created, by the constructor); Append and Finish throw
// std::invalid_argument / std::logic_error for rows of another size or type, too many or too few.
class GeoTiffWriter {
 public:
  GeoTiffWriter(const std::filesystem::path& path, int rows, int cols, int cv_type, const RasterGeoreference& georef,
                std::optional<double> nodata = std::nullopt, const GeoTiffOptions& options = {});
  ~GeoTiffWriter();
  GeoTiffWriter(const GeoTiffWriter&) = delete;
  GeoTiffWriter& operator=(const GeoTiffWriter&) = delete;

  void Append(const cv::Mat& rows);  // the next rows.rows rows (all columns, the raster's type)
  int rows_written() const;
  void Finish();

  struct State;

 private:
  std::unique_ptr<State> state_;
};

// Reads the first band of the GeoTIFF (or any GDAL raster) at `path` as a 1-channel CV_8U, CV_16U
// or CV_32F image. When given, `georef` receives the georeference (crs_wkt as WKT2, empty when
// the file has none) and `nodata` the band's nodata value (nullopt when unset). Throws
// sss::InputError naming `path` when the file cannot be opened, has another pixel type, or is
// not north-up with square pixels.
cv::Mat ReadGeoTiff(const std::filesystem::path& path, RasterGeoreference* georef,
                    std::optional<double>* nodata = nullptr);

}  // namespace sss::io
