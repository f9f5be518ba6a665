#include "sss/io/geotiff.h"

#include <cpl_error.h>
#include <cpl_string.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <libdeflate.h>
#include <tiffio.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "sss/core/error.h"
#include "sss/core/parallel.h"
#include "sss/io/atomic_file.h"
#include "sss/io/gdal_util.h"

namespace sss::io {
namespace {

namespace fs = std::filesystem;

GDALDataType GdalTypeOf(int cv_depth) {
  switch (cv_depth) {
    case CV_8U:
      return GDT_Byte;
    case CV_16U:
      return GDT_UInt16;
    case CV_32F:
      return GDT_Float32;
    default:
      return GDT_Unknown;
  }
}

int CvTypeOf(GDALDataType type) {
  switch (type) {
    case GDT_Byte:
      return CV_8UC1;
    case GDT_UInt16:
      return CV_16UC1;
    case GDT_Float32:
      return CV_32FC1;
    default:
      return -1;
  }
}

void CheckWritable(const cv::Mat& image, const RasterGeoreference& georef) {
  if (image.empty() || image.channels() != 1 || GdalTypeOf(image.depth()) == GDT_Unknown) {
    throw std::invalid_argument(
        "WriteGeoTiff: expected a non-empty 1-channel CV_8U, CV_16U or CV_32F image");
  }
  if (!std::isfinite(georef.north_max_m) || !std::isfinite(georef.east_min_m) ||
      !std::isfinite(georef.cell_size_m) || georef.cell_size_m <= 0.0) {
    throw std::invalid_argument(
        "WriteGeoTiff: expected a finite georeference with cell_size_m > 0");
  }
}

constexpr int kTilePx = 256;  // tile side, px (GDAL's default block)

// One libdeflate compressor per thread and level (0 or 1), freed with the thread.
libdeflate_compressor* ThreadCompressor(int level) {
  struct Owner {
    libdeflate_compressor* compressor = nullptr;
    ~Owner() { libdeflate_free_compressor(compressor); }
  };
  // Level 1: measured on a 2022 x 5018 float mosaic (paper) 0.48 s instead of 0.73 s at GDAL's
  // default 6; sonar speckle barely compresses at any level. Level 0: stored blocks only.
  thread_local Owner owners[2] = {{libdeflate_alloc_compressor(0)}, {libdeflate_alloc_compressor(1)}};
  libdeflate_compressor* compressor = owners[level == 0 ? 0 : 1].compressor;
  if (compressor == nullptr) throw std::bad_alloc();
  return compressor;
}

// The bytes of a tile DEFLATE tries before the whole tile is compressed (GeoTiffOptions::
// min_deflate_saving): 8 KiB, as rows spread evenly over the tile (32 of a byte raster's 256, 8
// of a float one's), so that a tile half without data (NaN, which compresses to nothing) is seen
// as such whichever half it is.
constexpr size_t kProbeBytes = 8192;

// The tile (kTilePx rows of `row_bytes`) as a zlib stream: DEFLATE level 1, or stored blocks when
// its probe rows shrink by less than `min_saving` (0: always level 1).
void CompressTile(const std::vector<uint8_t>& tile, size_t row_bytes, double min_saving, std::vector<uint8_t>& out) {
  int level = 1;
  const size_t probe_rows = std::min<size_t>(kTilePx, std::max<size_t>(1, kProbeBytes / row_bytes));
  if (min_saving > 0.0 && probe_rows < kTilePx) {
    thread_local std::vector<uint8_t> rows, probe;
    rows.resize(probe_rows * row_bytes);
    for (size_t k = 0; k < probe_rows; ++k)
      std::memcpy(rows.data() + k * row_bytes, tile.data() + (k * kTilePx / probe_rows) * row_bytes, row_bytes);
    libdeflate_compressor* fast = ThreadCompressor(1);
    probe.resize(libdeflate_deflate_compress_bound(fast, rows.size()));
    const size_t probe_bytes = libdeflate_deflate_compress(fast, rows.data(), rows.size(), probe.data(), probe.size());
    // 0 = did not fit the bound's buffer (cannot happen): compress as usual.
    if (probe_bytes > 0 && static_cast<double>(probe_bytes) > (1.0 - min_saving) * static_cast<double>(rows.size()))
      level = 0;
  }
  libdeflate_compressor* compressor = ThreadCompressor(level);
  out.resize(libdeflate_zlib_compress_bound(compressor, tile.size()));
  out.resize(libdeflate_zlib_compress(compressor, tile.data(), tile.size(), out.data(), out.size()));
}

// The pixels as a tiled TIFF of DEFLATE tiles (zlib streams, TIFF compression 8, no predictor;
// BigTIFF when the pixels take 4 GiB or more): what GDAL's GTiff driver writes with TILED=YES
// COMPRESS=DEFLATE ZLEVEL=1 (with stored blocks for the tiles that barely compress, see
// GeoTiffOptions), but the tiles compressed on `compression.threads` workers, a band of tile rows at
// a time, and written in order (GDAL's own NUM_THREADS crashes in Debian 12's 3.6.2, see
// geotiff.h). Pixels beyond the image in the last row and column of tiles are 0.
void WriteDeflateTiles(const fs::path& temp_path, const fs::path& path, const cv::Mat& image,
                       const GeoTiffOptions& compression) {
  std::string libtiff_error;
  auto on_error = [](TIFF*, void* user, const char* module, const char* format, va_list args) -> int {
    char text[512];
    std::vsnprintf(text, sizeof(text), format, args);
    std::string& error = *static_cast<std::string*>(user);
    if (error.empty()) error = fmt::format("{}{}{}", module ? module : "", module ? ": " : "", text);
    return 1;
  };
  auto on_warning = [](TIFF*, void*, const char*, const char*, va_list) -> int { return 1; };
  auto fail = [&](const std::string& what) {
    throw InputError(path.string(), "",
                     "cannot write GeoTIFF: " + what + (libtiff_error.empty() ? "" : " (libtiff: " + libtiff_error + ")"));
  };
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  TIFFOpenOptionsSetErrorHandlerExtR(options, on_error, &libtiff_error);
  TIFFOpenOptionsSetWarningHandlerExtR(options, on_warning, nullptr);
  const size_t element = image.elemSize();
  const bool big = static_cast<double>(image.total()) * static_cast<double>(element) >= 4294967296.0 - 268435456.0;
  TIFF* tiff = TIFFOpenExt(temp_path.c_str(), big ? "w8" : "w", options);
  TIFFOpenOptionsFree(options);
  if (tiff == nullptr) fail("cannot create the file (does the directory exist?)");
  struct Closer {
    TIFF* tiff;
    ~Closer() {
      if (tiff) TIFFClose(tiff);
    }
  } closer{tiff};
  const uint16_t sample_format = image.depth() == CV_32F ? SAMPLEFORMAT_IEEEFP : SAMPLEFORMAT_UINT;
  if (!TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(image.cols)) ||
      !TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(image.rows)) ||
      !TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, static_cast<uint16_t>(8 * element)) ||
      !TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, static_cast<uint16_t>(1)) ||
      !TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, sample_format) ||
      !TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, static_cast<uint16_t>(PHOTOMETRIC_MINISBLACK)) ||
      !TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, static_cast<uint16_t>(PLANARCONFIG_CONTIG)) ||
      !TIFFSetField(tiff, TIFFTAG_TILEWIDTH, static_cast<uint32_t>(kTilePx)) ||
      !TIFFSetField(tiff, TIFFTAG_TILELENGTH, static_cast<uint32_t>(kTilePx)) ||
      !TIFFSetField(tiff, TIFFTAG_COMPRESSION, static_cast<uint16_t>(COMPRESSION_ADOBE_DEFLATE)))
    fail("cannot set the TIFF tags");
  const int across = (image.cols + kTilePx - 1) / kTilePx, down = (image.rows + kTilePx - 1) / kTilePx;
  const size_t tile_bytes = static_cast<size_t>(kTilePx) * kTilePx * element;
  const int workers = std::max(1, compression.threads > 0 ? compression.threads : HardwareThreads());
  const int band = std::max(1, workers);  // tile rows compressed at a time
  std::vector<std::vector<uint8_t>> compressed(static_cast<size_t>(across) * band);
  for (int first = 0; first < down; first += band) {
    const int rows_of_tiles = std::min(band, down - first);
    ParallelFor(0, across * rows_of_tiles, [&](int k) {
      const int tile_row = first + k / across, tile_col = k % across;
      thread_local std::vector<uint8_t> tile;
      tile.assign(tile_bytes, 0);
      const int r0 = tile_row * kTilePx, c0 = tile_col * kTilePx;
      const int rows = std::min(kTilePx, image.rows - r0), cols = std::min(kTilePx, image.cols - c0);
      for (int r = 0; r < rows; ++r)
        std::memcpy(tile.data() + static_cast<size_t>(r) * kTilePx * element, image.ptr(r0 + r) + c0 * element,
                    cols * element);
      CompressTile(tile, kTilePx * element, compression.min_deflate_saving, compressed[k]);
    }, workers);
    for (int k = 0; k < across * rows_of_tiles; ++k) {
      const uint32_t index = static_cast<uint32_t>((first + k / across) * across + k % across);
      if (compressed[k].empty() ||
          TIFFWriteRawTile(tiff, index, compressed[k].data(), static_cast<tmsize_t>(compressed[k].size())) < 0)
        fail(fmt::format("cannot write tile {}", index));
    }
  }
  closer.tiff = nullptr;
  const bool written = TIFFFlush(tiff) != 0;  // the directory
  TIFFClose(tiff);
  if (!written || !libtiff_error.empty()) fail("cannot write the TIFF directory");
}

// Writes the GeoTIFF at `temp_path`: the tiles (WriteDeflateTiles), then the georeference and
// nodata by GDAL; errors become an InputError naming `path`.
void WriteWithGdal(const fs::path& temp_path, const fs::path& path, const cv::Mat& image,
                   const RasterGeoreference& georef, std::optional<double> nodata, const GeoTiffOptions& options) {
  OGRSpatialReference srs;
  {
    ScopedGdalErrors errors;
    if (!georef.crs_wkt.empty()) {
      if (srs.importFromWkt(georef.crs_wkt.c_str()) != OGRERR_NONE)
        throw InputError(path.string(), "", "cannot write GeoTIFF: " + errors.Describe("invalid CRS WKT"));
      srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    }
  }
  WriteDeflateTiles(temp_path, path, image, options);

  ScopedGdalErrors errors;
  auto fail = [&](const std::string& what) {
    throw InputError(path.string(), "", "cannot write GeoTIFF: " + errors.Describe(what));
  };
  GdalDatasetPtr dataset(GDALDataset::Open(temp_path.c_str(), GDAL_OF_RASTER | GDAL_OF_UPDATE));
  if (dataset == nullptr) fail("GDAL cannot open the tiles written");
  double geotransform[6] = {georef.east_min_m,  georef.cell_size_m, 0.0, georef.north_max_m, 0.0,
                            -georef.cell_size_m};
  if (dataset->SetGeoTransform(geotransform) != CE_None) fail("cannot set the geotransform");
  if (!georef.crs_wkt.empty() && dataset->SetSpatialRef(&srs) != CE_None) fail("cannot set CRS");
  GDALRasterBand* band = dataset->GetRasterBand(1);
  if (nodata.has_value() && band->SetNoDataValue(*nodata) != CE_None) {
    fail("cannot set the nodata value");
  }
  dataset.reset();  // GDALClose writes the GeoTIFF tags; its errors are collected too
  if (errors.Failed()) fail("GDAL reported errors while writing");
}

}  // namespace

std::string GeoTiffOptions::Check() const {
  if (threads < 0) return fmt::format("threads: expected 0 (all cores) or more, got {}", threads);
  if (!(min_deflate_saving >= 0.0 && min_deflate_saving <= 1.0))
    return fmt::format("min_deflate_saving: expected a fraction in [0, 1], got {}", min_deflate_saving);
  return "";
}

void WriteGeoTiff(const fs::path& path, const cv::Mat& image, const RasterGeoreference& georef,
                  std::optional<double> nodata, const GeoTiffOptions& options) {
  CheckWritable(image, georef);
  if (const std::string error = options.Check(); !error.empty())
    throw std::invalid_argument("WriteGeoTiff: " + error);
  RegisterGdalAndCodecsOnce();
  WriteFileAtomicallyWith(path, [&](const fs::path& temp_path) {
    WriteWithGdal(temp_path, path, image, georef, nodata, options);
    return true;
  });
}

cv::Mat ReadGeoTiff(const fs::path& path, RasterGeoreference* georef,
                    std::optional<double>* nodata) {
  RegisterGdalAndCodecsOnce();
  ScopedGdalErrors errors;
  auto fail = [&](const std::string& what) {
    throw InputError(path.string(), "", errors.Describe(what));
  };
  GdalDatasetPtr dataset(GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (dataset == nullptr) fail("cannot open as a raster");
  if (dataset->GetRasterCount() < 1) fail("expected at least one raster band");
  GDALRasterBand* band = dataset->GetRasterBand(1);
  const int cv_type = CvTypeOf(band->GetRasterDataType());
  if (cv_type < 0) {
    fail(fmt::format("band 1: expected pixel type Byte, UInt16 or Float32, found {}",
                     GDALGetDataTypeName(band->GetRasterDataType())));
  }
  cv::Mat image(dataset->GetRasterYSize(), dataset->GetRasterXSize(), cv_type);
  if (band->RasterIO(GF_Read, 0, 0, image.cols, image.rows, image.data, image.cols, image.rows,
                     band->GetRasterDataType(), static_cast<GSpacing>(image.elemSize()),
                     static_cast<GSpacing>(image.step), nullptr) != CE_None) {
    fail("cannot read the pixels");
  }

  if (georef != nullptr) {
    double geotransform[6];
    if (dataset->GetGeoTransform(geotransform) != CE_None) fail("expected a geotransform");
    if (geotransform[2] != 0.0 || geotransform[4] != 0.0 || geotransform[1] <= 0.0 ||
        geotransform[5] != -geotransform[1]) {
      fail(fmt::format("expected a north-up geotransform with square pixels, found [{}]",
                       fmt::join(geotransform, ", ")));
    }
    RasterGeoreference result;
    result.east_min_m = geotransform[0];
    result.cell_size_m = geotransform[1];
    result.north_max_m = geotransform[3];
    if (const OGRSpatialReference* srs = dataset->GetSpatialRef(); srs != nullptr) {
      const char* const options[] = {"FORMAT=WKT2_2019", nullptr};
      char* wkt = nullptr;
      if (srs->exportToWkt(&wkt, options) != OGRERR_NONE || wkt == nullptr) {
        CPLFree(wkt);
        fail("cannot export the CRS as WKT2");
      }
      result.crs_wkt = wkt;
      CPLFree(wkt);
    }
    *georef = std::move(result);
  }
  if (nodata != nullptr) {
    int has_nodata = 0;
    const double value = band->GetNoDataValue(&has_nodata);
    *nodata = has_nodata != 0 ? std::optional<double>(value) : std::nullopt;
  }
  return image;
}

}  // namespace sss::io
