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
#include <memory>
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

void CheckWritable(int rows, int cols, int cv_type, const RasterGeoreference& georef) {
  if (rows <= 0 || cols <= 0 || CV_MAT_CN(cv_type) != 1 || GdalTypeOf(CV_MAT_DEPTH(cv_type)) == GDT_Unknown) {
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
// geotiff.h). The rows come in order, any number at a time; whole rows of tiles are compressed
// from the caller's rows, the rest kept until the next rows complete them. Pixels beyond the image
// in the last row and column of tiles are 0.
class TileFile {
 public:
  TileFile(const fs::path& temp_path, const fs::path& path, int rows, int cols, int cv_type,
           const GeoTiffOptions& compression)
      : path_(path), rows_(rows), cols_(cols), type_(cv_type), element_(CV_ELEM_SIZE(cv_type)),
        compression_(compression) {
    TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetErrorHandlerExtR(options, OnError, &libtiff_error_);
    TIFFOpenOptionsSetWarningHandlerExtR(options, OnWarning, nullptr);
    const bool big = static_cast<double>(rows) * cols * static_cast<double>(element_) >= 4294967296.0 - 268435456.0;
    tiff_.reset(TIFFOpenExt(temp_path.c_str(), big ? "w8" : "w", options));
    TIFFOpenOptionsFree(options);
    if (tiff_ == nullptr) Fail("cannot create the file (does the directory exist?)");
    const uint16_t sample_format = CV_MAT_DEPTH(cv_type) == CV_32F ? SAMPLEFORMAT_IEEEFP : SAMPLEFORMAT_UINT;
    if (!TIFFSetField(tiff_.get(), TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(cols)) ||
        !TIFFSetField(tiff_.get(), TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(rows)) ||
        !TIFFSetField(tiff_.get(), TIFFTAG_BITSPERSAMPLE, static_cast<uint16_t>(8 * element_)) ||
        !TIFFSetField(tiff_.get(), TIFFTAG_SAMPLESPERPIXEL, static_cast<uint16_t>(1)) ||
        !TIFFSetField(tiff_.get(), TIFFTAG_SAMPLEFORMAT, sample_format) ||
        !TIFFSetField(tiff_.get(), TIFFTAG_PHOTOMETRIC, static_cast<uint16_t>(PHOTOMETRIC_MINISBLACK)) ||
        !TIFFSetField(tiff_.get(), TIFFTAG_PLANARCONFIG, static_cast<uint16_t>(PLANARCONFIG_CONTIG)) ||
        !TIFFSetField(tiff_.get(), TIFFTAG_TILEWIDTH, static_cast<uint32_t>(kTilePx)) ||
        !TIFFSetField(tiff_.get(), TIFFTAG_TILELENGTH, static_cast<uint32_t>(kTilePx)) ||
        !TIFFSetField(tiff_.get(), TIFFTAG_COMPRESSION, static_cast<uint16_t>(COMPRESSION_ADOBE_DEFLATE)))
      Fail("cannot set the TIFF tags");
  }
  TileFile(const TileFile&) = delete;
  TileFile& operator=(const TileFile&) = delete;

  int rows_written() const { return next_row_ + pending_rows_; }

  void Append(const cv::Mat& rows) {
    if (rows.empty()) return;
    if (rows.cols != cols_ || rows.type() != type_ || rows_written() + rows.rows > rows_)
      throw std::invalid_argument(fmt::format("GeoTiffWriter: expected at most {} more rows of {} columns of the "
                                              "raster's type, got {} x {}",
                                              rows_ - rows_written(), cols_, rows.rows, rows.cols));
    int r = 0;
    if (pending_rows_ > 0 || rows.rows < std::min(kTilePx, rows_ - next_row_)) {  // complete the kept row of tiles
      if (pending_.empty()) pending_.create(kTilePx, cols_, type_);
      const int n = std::min(rows.rows, std::min(kTilePx, rows_ - next_row_) - pending_rows_);
      rows.rowRange(0, n).copyTo(pending_.rowRange(pending_rows_, pending_rows_ + n));
      pending_rows_ += n;
      r = n;
      if (pending_rows_ == std::min(kTilePx, rows_ - next_row_)) {
        WriteTileRows(pending_.rowRange(0, pending_rows_));
        pending_rows_ = 0;
      }
    }
    // Whole rows of tiles from the caller's rows (the last row of tiles of the image may be short).
    const int remaining = rows.rows - r;
    int whole = remaining / kTilePx * kTilePx;
    if (next_row_ + remaining == rows_) whole = remaining;
    if (whole > 0) WriteTileRows(rows.rowRange(r, r + whole));
    r += whole;
    if (r < rows.rows) {  // the start of the next row of tiles
      if (pending_.empty()) pending_.create(kTilePx, cols_, type_);
      rows.rowRange(r, rows.rows).copyTo(pending_.rowRange(0, rows.rows - r));
      pending_rows_ = rows.rows - r;
    }
  }

  // After every row: the TIFF directory.
  void Close() {
    if (rows_written() != rows_)
      throw std::logic_error(fmt::format("GeoTiffWriter: {} of {} rows written", rows_written(), rows_));
    TIFF* tiff = tiff_.release();
    const bool written = TIFFFlush(tiff) != 0;  // the directory
    TIFFClose(tiff);
    if (!written || !libtiff_error_.empty()) Fail("cannot write the TIFF directory");
  }

 private:
  static int OnError(TIFF*, void* user, const char* module, const char* format, va_list args) {
    char text[512];
    std::vsnprintf(text, sizeof(text), format, args);
    std::string& error = *static_cast<std::string*>(user);
    if (error.empty()) error = fmt::format("{}{}{}", module ? module : "", module ? ": " : "", text);
    return 1;
  }
  static int OnWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(path_.string(), "",
                     "cannot write GeoTIFF: " + what + (libtiff_error_.empty() ? "" : " (libtiff: " + libtiff_error_ + ")"));
  }

  // Image rows [next_row_, next_row_ + rows.rows): whole rows of tiles, or the image's last rows.
  void WriteTileRows(const cv::Mat& rows) {
    const int across = (cols_ + kTilePx - 1) / kTilePx;
    const int down = (rows.rows + kTilePx - 1) / kTilePx;
    const size_t tile_bytes = static_cast<size_t>(kTilePx) * kTilePx * element_;
    const int workers = std::max(1, compression_.threads > 0 ? compression_.threads : HardwareThreads());
    const int band = workers;  // tile rows compressed at a time
    compressed_.resize(static_cast<size_t>(across) * band);
    const int first_tile_row = next_row_ / kTilePx;
    for (int first = 0; first < down; first += band) {
      const int rows_of_tiles = std::min(band, down - first);
      ParallelFor(0, across * rows_of_tiles, [&](int k) {
        const int tile_row = first + k / across, tile_col = k % across;
        thread_local std::vector<uint8_t> tile;
        tile.assign(tile_bytes, 0);
        const int r0 = tile_row * kTilePx, c0 = tile_col * kTilePx;
        const int n = std::min(kTilePx, rows.rows - r0), cols = std::min(kTilePx, cols_ - c0);
        for (int r = 0; r < n; ++r)
          std::memcpy(tile.data() + static_cast<size_t>(r) * kTilePx * element_, rows.ptr(r0 + r) + c0 * element_,
                      cols * element_);
        CompressTile(tile, kTilePx * element_, compression_.min_deflate_saving, compressed_[k]);
      }, workers);
      for (int k = 0; k < across * rows_of_tiles; ++k) {
        const uint32_t index = static_cast<uint32_t>((first_tile_row + first + k / across) * across + k % across);
        if (compressed_[k].empty() ||
            TIFFWriteRawTile(tiff_.get(), index, compressed_[k].data(), static_cast<tmsize_t>(compressed_[k].size())) < 0)
          Fail(fmt::format("cannot write tile {}", index));
      }
    }
    next_row_ += rows.rows;
  }

  fs::path path_;
  int rows_, cols_, type_;
  size_t element_;
  GeoTiffOptions compression_;
  std::string libtiff_error_;
  struct Closer {
    void operator()(TIFF* tiff) const { TIFFClose(tiff); }
  };
  std::unique_ptr<TIFF, Closer> tiff_;
  int next_row_ = 0;      // rows written to the file (whole rows of tiles)
  cv::Mat pending_;       // the next row of tiles while it is incomplete
  int pending_rows_ = 0;  // rows of pending_ filled
  std::vector<std::vector<uint8_t>> compressed_;
};

// The CRS of `georef` (checked before any pixel is written).
OGRSpatialReference ParseCrs(const RasterGeoreference& georef, const fs::path& path) {
  OGRSpatialReference srs;
  ScopedGdalErrors errors;
  if (!georef.crs_wkt.empty()) {
    if (srs.importFromWkt(georef.crs_wkt.c_str()) != OGRERR_NONE)
      throw InputError(path.string(), "", "cannot write GeoTIFF: " + errors.Describe("invalid CRS WKT"));
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  }
  return srs;
}

// The georeference and nodata of the tiles at `temp_path`, by GDAL; errors become an InputError
// naming `path`.
void AddGeoreference(const fs::path& temp_path, const fs::path& path, const RasterGeoreference& georef,
                     const OGRSpatialReference& srs, std::optional<double> nodata) {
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

struct GeoTiffWriter::State {
  State(const fs::path& path, int rows, int cols, int cv_type, const RasterGeoreference& georef,
        std::optional<double> nodata, const GeoTiffOptions& options)
      : file(path), georef(georef), srs(ParseCrs(georef, path)), nodata(nodata),
        tiles(file.temp_path(), path, rows, cols, cv_type, options) {}
  AtomicFile file;
  RasterGeoreference georef;
  OGRSpatialReference srs;
  std::optional<double> nodata;
  TileFile tiles;
  bool finished = false;
};

namespace {
const GeoTiffOptions& Checked(const GeoTiffOptions& options) {
  if (const std::string error = options.Check(); !error.empty()) throw std::invalid_argument("WriteGeoTiff: " + error);
  return options;
}
}  // namespace

GeoTiffWriter::GeoTiffWriter(const fs::path& path, int rows, int cols, int cv_type, const RasterGeoreference& georef,
                             std::optional<double> nodata, const GeoTiffOptions& options) {
  CheckWritable(rows, cols, cv_type, georef);
  Checked(options);
  RegisterGdalAndCodecsOnce();
  state_ = std::make_unique<State>(path, rows, cols, cv_type, georef, nodata, options);
}

GeoTiffWriter::~GeoTiffWriter() = default;

void GeoTiffWriter::Append(const cv::Mat& rows) {
  if (state_->finished) throw std::logic_error("GeoTiffWriter::Append after Finish");
  state_->tiles.Append(rows);
}

int GeoTiffWriter::rows_written() const { return state_->tiles.rows_written(); }

void GeoTiffWriter::Finish() {
  if (state_->finished) throw std::logic_error("GeoTiffWriter::Finish called twice");
  state_->tiles.Close();
  AddGeoreference(state_->file.temp_path(), state_->file.path(), state_->georef, state_->srs, state_->nodata);
  state_->file.Commit();
  state_->finished = true;
}

void WriteGeoTiff(const fs::path& path, const cv::Mat& image, const RasterGeoreference& georef,
                  std::optional<double> nodata, const GeoTiffOptions& options) {
  if (image.empty()) CheckWritable(0, 0, image.type(), georef);
  GeoTiffWriter writer(path, image.rows, image.cols, image.type(), georef, nodata, options);
  writer.Append(image);
  writer.Finish();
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
