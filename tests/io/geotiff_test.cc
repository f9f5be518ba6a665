#include "sss/io/geotiff.h"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <string>

#include "io_test_util.h"
#include "sss/geo/local_frame.h"

namespace sss::io {
namespace {

namespace fs = std::filesystem;
using testing::Contains;
using testing::InputErrorMessage;

std::string ScotsmanCrs() {
  GeodeticOrigin origin;
  origin.latitude_deg = 48.4455;
  origin.longitude_deg = -68.828;
  return geo::LocalFrame(origin).CrsWkt();
}

// 300 x 270 (more than one 256 x 256 tile), values varying per pixel, with a NaN stripe.
cv::Mat_<float> FloatRaster() {
  cv::Mat_<float> image(300, 270);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      image(r, c) = (r % 7 == 3 && c > 100) ? std::numeric_limits<float>::quiet_NaN()
                                            : 0.001f * static_cast<float>(r * 1000 + c) - 17.0f;
    }
  }
  return image;
}

// 1100 x 777: 5 x 4 tiles, the last row and column partial; NaN every 11th diagonal.
cv::Mat_<float> FiveByFourTiles() {
  cv::Mat_<float> image(1100, 777);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
      image(r, c) = (r + c) % 11 == 0 ? std::numeric_limits<float>::quiet_NaN()
                                      : std::sin(0.01f * static_cast<float>(r * c)) * 100.0f + static_cast<float>(c);
  return image;
}

bool SameCrs(const std::string& a, const std::string& b) {
  OGRSpatialReference srs_a;
  OGRSpatialReference srs_b;
  return srs_a.importFromWkt(a.c_str()) == OGRERR_NONE &&
         srs_b.importFromWkt(b.c_str()) == OGRERR_NONE && srs_a.IsSame(&srs_b);
}

TEST(GeoTiffTest, FloatRasterWithNanNodataAndCrsRoundTrips) {
  const testing::ScratchDir scratch;
  const fs::path path = scratch.path() / "mosaic.tif";
  const cv::Mat_<float> image = FloatRaster();
  RasterGeoreference georef;
  georef.north_max_m = 125.25;
  georef.east_min_m = -60.5;
  georef.cell_size_m = 0.1;
  georef.crs_wkt = ScotsmanCrs();
  WriteGeoTiff(path, image, georef, std::numeric_limits<double>::quiet_NaN());

  // Only the destination exists: the temporary sibling was renamed.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(scratch.path())) ++files;
  EXPECT_EQ(files, 1);

  RasterGeoreference read_georef;
  std::optional<double> nodata;
  const cv::Mat read = ReadGeoTiff(path, &read_georef, &nodata);
  ASSERT_EQ(read.type(), CV_32FC1);
  ASSERT_EQ(read.rows, image.rows);
  ASSERT_EQ(read.cols, image.cols);
  int nans = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const float expected = image(r, c);
      const float actual = read.at<float>(r, c);
      if (std::isnan(expected)) {
        EXPECT_TRUE(std::isnan(actual)) << r << ", " << c;
        ++nans;
      } else {
        ASSERT_EQ(actual, expected) << r << ", " << c;
      }
    }
  }
  EXPECT_GT(nans, 0);
  ASSERT_TRUE(nodata.has_value());
  EXPECT_TRUE(std::isnan(*nodata));
  EXPECT_EQ(read_georef.north_max_m, 125.25);
  EXPECT_EQ(read_georef.east_min_m, -60.5);
  EXPECT_EQ(read_georef.cell_size_m, 0.1);
  EXPECT_TRUE(SameCrs(read_georef.crs_wkt, georef.crs_wkt)) << read_georef.crs_wkt;
}

TEST(GeoTiffTest, WritesTiledDeflateWithTheDocumentedGeotransform) {
  const testing::ScratchDir scratch;
  const fs::path path = scratch.path() / "mosaic.tif";
  RasterGeoreference georef;
  georef.north_max_m = 10.0;
  georef.east_min_m = 20.0;
  georef.cell_size_m = 0.5;
  WriteGeoTiff(path, FloatRaster(), georef);

  GDALDataset* dataset = GDALDataset::Open(path.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY);
  ASSERT_NE(dataset, nullptr);
  double geotransform[6];
  ASSERT_EQ(dataset->GetGeoTransform(geotransform), CE_None);
  EXPECT_EQ(geotransform[0], 20.0);
  EXPECT_EQ(geotransform[1], 0.5);
  EXPECT_EQ(geotransform[2], 0.0);
  EXPECT_EQ(geotransform[3], 10.0);
  EXPECT_EQ(geotransform[4], 0.0);
  EXPECT_EQ(geotransform[5], -0.5);
  const char* compression = dataset->GetMetadataItem("COMPRESSION", "IMAGE_STRUCTURE");
  EXPECT_STREQ(compression, "DEFLATE");
  int block_x = 0;
  int block_y = 0;
  dataset->GetRasterBand(1)->GetBlockSize(&block_x, &block_y);
  EXPECT_EQ(block_x, 256);  // tiled: square blocks, not strips of the image width
  EXPECT_EQ(block_y, 256);
  EXPECT_EQ(dataset->GetSpatialRef(), nullptr);  // no CRS given, none written
  GDALClose(GDALDataset::ToHandle(dataset));

  RasterGeoreference read_georef;
  std::optional<double> nodata = 5.0;
  ReadGeoTiff(path, &read_georef, &nodata);
  EXPECT_TRUE(read_georef.crs_wkt.empty());
  EXPECT_FALSE(nodata.has_value());
}

// The tiles are compressed on several threads a band of tile rows at a time: the file is the
// same byte for byte as with one, and a raster of several bands of partial tiles reads back as
// written (NaN nodata, CRS and all).
TEST(GeoTiffTest, ThreadsDoNotChangeTheFile) {
  const testing::ScratchDir scratch;
  const cv::Mat_<float> image = FiveByFourTiles();
  RasterGeoreference georef;
  georef.north_max_m = 500.0;
  georef.east_min_m = -250.0;
  georef.cell_size_m = 0.25;
  georef.crs_wkt = ScotsmanCrs();
  const fs::path one = scratch.path() / "one.tif", three = scratch.path() / "three.tif";
  WriteGeoTiff(one, image, georef, std::numeric_limits<double>::quiet_NaN(), {.threads = 1});
  WriteGeoTiff(three, image, georef, std::numeric_limits<double>::quiet_NaN(), {.threads = 3});
  EXPECT_EQ(testing::ReadText(one), testing::ReadText(three));  // (bytes)
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(scratch.path())) ++files;
  EXPECT_EQ(files, 2u);  // no temporary or .aux.xml left

  RasterGeoreference read_georef;
  std::optional<double> nodata;
  const cv::Mat read = ReadGeoTiff(three, &read_georef, &nodata);
  ASSERT_EQ(read.type(), CV_32FC1);
  ASSERT_EQ(read.size(), image.size());
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const float expected = image(r, c), got = read.at<float>(r, c);
      if (std::isnan(expected)) {
        ASSERT_TRUE(std::isnan(got)) << r << ", " << c;
      } else {
        ASSERT_EQ(got, expected) << r << ", " << c;
      }
    }
  ASSERT_TRUE(nodata.has_value());
  EXPECT_TRUE(std::isnan(*nodata));
  EXPECT_EQ(read_georef.north_max_m, 500.0);
  EXPECT_EQ(read_georef.east_min_m, -250.0);
  EXPECT_EQ(read_georef.cell_size_m, 0.25);
  EXPECT_TRUE(SameCrs(read_georef.crs_wkt, georef.crs_wkt));
}

// Rows appended in any chunks (one row, parts of a row of tiles, several rows of tiles, the
// partial last one) make WriteGeoTiff's file, byte for byte, for float and byte rasters; nothing
// is in place until Finish, and a writer given up leaves no file.
TEST(GeoTiffTest, WriterAppendingRowsInChunksWritesWriteGeoTiffsFile) {
  const testing::ScratchDir scratch;
  const cv::Mat_<float> image = FiveByFourTiles();
  cv::Mat_<uchar> bytes(image.size());
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) bytes(r, c) = static_cast<uchar>((r / 3 + c / 5) % 7);
  RasterGeoreference georef;
  georef.north_max_m = 500.0;
  georef.east_min_m = -250.0;
  georef.cell_size_m = 0.25;
  georef.crs_wkt = ScotsmanCrs();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  WriteGeoTiff(scratch.path() / "whole.tif", image, georef, nan, {.threads = 2});
  WriteGeoTiff(scratch.path() / "whole8.tif", bytes, georef, std::nullopt, {.threads = 1});
  const std::vector<std::vector<int>> chunkings = {
      {1100}, {1, 255, 256, 300, 288}, {4, 4, 4, 600, 488}, {513, 1, 586}, {256, 256, 256, 256, 76}};
  for (const std::vector<int>& chunks : chunkings) {
    fs::remove(scratch.path() / "bands.tif");
    fs::remove(scratch.path() / "bands8.tif");
    {
      GeoTiffWriter writer(scratch.path() / "bands.tif", image.rows, image.cols, CV_32FC1, georef, nan, {.threads = 2});
      GeoTiffWriter writer8(scratch.path() / "bands8.tif", image.rows, image.cols, CV_8UC1, georef, std::nullopt,
                            {.threads = 1});
      int row = 0;
      for (const int n : chunks) {
        writer.Append(image.rowRange(row, row + n));
        writer8.Append(bytes.rowRange(row, row + n));
        row += n;
        EXPECT_EQ(writer.rows_written(), row);
        EXPECT_FALSE(fs::exists(scratch.path() / "bands.tif"));  // not before Finish
      }
      writer.Finish();
      writer8.Finish();
    }
    EXPECT_EQ(testing::ReadText(scratch.path() / "bands.tif"), testing::ReadText(scratch.path() / "whole.tif"))
        << chunks.size() << " chunks";
    EXPECT_EQ(testing::ReadText(scratch.path() / "bands8.tif"), testing::ReadText(scratch.path() / "whole8.tif"))
        << chunks.size() << " chunks";
  }
  // Misuse: rows of another width or type, too many, too few; given up: no file, no temporary.
  {
    GeoTiffWriter writer(scratch.path() / "bad.tif", 10, 20, CV_32FC1, georef);
    EXPECT_THROW(writer.Append(cv::Mat_<float>(2, 21, 0.0f)), std::invalid_argument);
    EXPECT_THROW(writer.Append(cv::Mat_<uchar>(2, 20, uchar{0})), std::invalid_argument);
    EXPECT_THROW(writer.Append(cv::Mat_<float>(11, 20, 0.0f)), std::invalid_argument);
    writer.Append(cv::Mat_<float>(4, 20, 0.0f));
    EXPECT_THROW(writer.Finish(), std::logic_error);  // 4 of 10 rows
  }
  EXPECT_THROW(GeoTiffWriter(scratch.path() / "empty.tif", 0, 20, CV_32FC1, georef), std::invalid_argument);
  EXPECT_THROW(GeoTiffWriter(scratch.path() / "rgb.tif", 4, 4, CV_8UC3, georef), std::invalid_argument);
  EXPECT_THROW(GeoTiffWriter(scratch.path() / "no" / "dir.tif", 4, 4, CV_8UC1, georef), InputError);
  size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(scratch.path())) ++files;
  EXPECT_EQ(files, 4u);  // whole, whole8, bands, bands8
}

TEST(GeoTiffTest, EightAndSixteenBitRastersRoundTrip) {
  const testing::ScratchDir scratch;
  cv::Mat_<std::uint8_t> bytes(37, 41);
  cv::Mat_<std::uint16_t> words(37, 41);
  for (int r = 0; r < bytes.rows; ++r) {
    for (int c = 0; c < bytes.cols; ++c) {
      bytes(r, c) = static_cast<std::uint8_t>((r * 31 + c * 7) % 256);
      words(r, c) = static_cast<std::uint16_t>(r * 1500 + c);
    }
  }
  RasterGeoreference georef;
  georef.crs_wkt = ScotsmanCrs();
  WriteGeoTiff(scratch.path() / "bytes.tif", bytes, georef, 0.0);
  WriteGeoTiff(scratch.path() / "words.tif", words, georef);

  std::optional<double> nodata;
  const cv::Mat read_bytes = ReadGeoTiff(scratch.path() / "bytes.tif", nullptr, &nodata);
  ASSERT_EQ(read_bytes.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(read_bytes, bytes, cv::NORM_INF), 0.0);
  EXPECT_EQ(nodata, 0.0);
  const cv::Mat read_words = ReadGeoTiff(scratch.path() / "words.tif", nullptr);
  ASSERT_EQ(read_words.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(read_words, words, cv::NORM_INF), 0.0);
}

TEST(GeoTiffTest, ReportsUnwritableAndUnreadablePaths) {
  const testing::ScratchDir scratch;
  const fs::path missing_dir = scratch.path() / "no_such_dir" / "mosaic.tif";
  const std::string message =
      InputErrorMessage([&] { WriteGeoTiff(missing_dir, FloatRaster(), RasterGeoreference{}); });
  EXPECT_TRUE(Contains(message, missing_dir.string()));
  EXPECT_FALSE(fs::exists(scratch.path() / "no_such_dir"));

  const fs::path missing_file = scratch.path() / "absent.tif";
  EXPECT_TRUE(Contains(InputErrorMessage([&] { ReadGeoTiff(missing_file, nullptr); }),
                       missing_file.string()));

  RasterGeoreference bad_crs;
  bad_crs.crs_wkt = "not a CRS";
  EXPECT_TRUE(Contains(
      InputErrorMessage([&] { WriteGeoTiff(scratch.path() / "bad.tif", FloatRaster(), bad_crs); }),
      "CRS"));
  EXPECT_FALSE(fs::exists(scratch.path() / "bad.tif"));
}

TEST(GeoTiffTest, RejectsUnsupportedImages) {
  const testing::ScratchDir scratch;
  EXPECT_THROW(WriteGeoTiff(scratch.path() / "a.tif", cv::Mat(), {}), std::invalid_argument);
  EXPECT_THROW(WriteGeoTiff(scratch.path() / "b.tif", cv::Mat(4, 4, CV_8UC3), {}),
               std::invalid_argument);
  EXPECT_THROW(WriteGeoTiff(scratch.path() / "c.tif", cv::Mat(4, 4, CV_64FC1), {}),
               std::invalid_argument);
  RasterGeoreference zero_cell;
  zero_cell.cell_size_m = 0.0;
  EXPECT_THROW(WriteGeoTiff(scratch.path() / "d.tif", cv::Mat(4, 4, CV_8UC1), zero_cell),
               std::invalid_argument);
  EXPECT_THROW(WriteGeoTiff(scratch.path() / "e.tif", cv::Mat(4, 4, CV_8UC1), {}, std::nullopt,
                            {.min_deflate_saving = 1.5}),
               std::invalid_argument);
  EXPECT_THROW(WriteGeoTiff(scratch.path() / "f.tif", cv::Mat(4, 4, CV_8UC1), {}, std::nullopt, {.threads = -1}),
               std::invalid_argument);
}

// Four 256 x 256 tiles: speckle (exponential intensities, as sonar's, which DEFLATE shrinks by
// about a tenth), a constant, NaN (no data) and a smooth ramp.
cv::Mat_<float> SpeckleAndSmoothTiles() {
  cv::Mat_<float> image(512, 512);
  cv::RNG rng(7);
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const int tile = (r / 256) * 2 + c / 256;
      image(r, c) = tile == 0   ? static_cast<float>(-std::log(1.0 - rng.uniform(0.0, 1.0)))
                    : tile == 1 ? 0.75f
                    : tile == 2 ? std::numeric_limits<float>::quiet_NaN()
                                : 0.01f * static_cast<float>(r + c);
    }
  return image;
}

TEST(GeoTiffTest, TilesThatBarelyCompressAreStoredAndReadBackExactly) {
  const testing::ScratchDir scratch;
  const cv::Mat_<float> image = SpeckleAndSmoothTiles();
  RasterGeoreference georef;
  georef.cell_size_m = 0.25;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const fs::path stored = scratch.path() / "stored.tif", compressed = scratch.path() / "compressed.tif",
                 all_stored = scratch.path() / "all_stored.tif";
  WriteGeoTiff(stored, image, georef, nan);  // the default: the speckle tile stored
  WriteGeoTiff(compressed, image, georef, nan, {.min_deflate_saving = 0.0});
  WriteGeoTiff(all_stored, image, georef, nan, {.min_deflate_saving = 1.0});
  constexpr double kTileBytes = 256.0 * 256.0 * 4.0;
  const double stored_bytes = static_cast<double>(fs::file_size(stored));
  const double compressed_bytes = static_cast<double>(fs::file_size(compressed));
  const double all_stored_bytes = static_cast<double>(fs::file_size(all_stored));
  // The speckle tile: DEFLATE saves between 2 % and 12 % of it (the other three shrink to almost
  // nothing), stored it takes its own size.
  EXPECT_GT(stored_bytes - compressed_bytes, 0.02 * kTileBytes);
  EXPECT_LT(stored_bytes - compressed_bytes, 0.12 * kTileBytes);
  EXPECT_GT(stored_bytes, kTileBytes);
  EXPECT_LT(stored_bytes, 1.1 * kTileBytes);
  EXPECT_GT(all_stored_bytes, 4.0 * kTileBytes);  // every tile stored
  for (const fs::path& path : {stored, compressed, all_stored}) {
    const cv::Mat read = ReadGeoTiff(path, nullptr);
    ASSERT_EQ(read.type(), CV_32FC1) << path;
    ASSERT_EQ(read.size(), image.size()) << path;
    for (int r = 0; r < image.rows; ++r)
      for (int c = 0; c < image.cols; ++c) {
        const float expected = image(r, c), got = read.at<float>(r, c);
        if (std::isnan(expected)) {
          ASSERT_TRUE(std::isnan(got)) << path << " " << r << ", " << c;
        } else {
          ASSERT_EQ(got, expected) << path << " " << r << ", " << c;
        }
      }
  }
}

}  // namespace
}  // namespace sss::io
