#include "sss/io/geotiff.h"

#include <cpl_error.h>
#include <cpl_string.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gdal.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sss/core/error.h"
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

// Creates the GeoTIFF at `temp_path`; GDAL errors become an InputError naming `path`.
void WriteWithGdal(const fs::path& temp_path, const fs::path& path, const cv::Mat& image,
                   const RasterGeoreference& georef, std::optional<double> nodata) {
  ScopedGdalErrors errors;
  auto fail = [&](const std::string& what) {
    throw InputError(path.string(), "", "cannot write GeoTIFF: " + errors.Describe(what));
  };
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (driver == nullptr) fail("GDAL has no GTiff driver");

  OGRSpatialReference srs;
  if (!georef.crs_wkt.empty()) {
    if (srs.importFromWkt(georef.crs_wkt.c_str()) != OGRERR_NONE) fail("invalid CRS WKT");
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  }

  CPLStringList create_options;
  create_options.SetNameValue("TILED", "YES");
  create_options.SetNameValue("COMPRESS", "DEFLATE");
  // Measured on a 2022 x 5018 float mosaic (paper): level 1 writes in 0.48 s instead of 0.73 s;
  // sonar speckle barely compresses at any level.
  create_options.SetNameValue("ZLEVEL", "1");
  GdalDatasetPtr dataset(driver->Create(temp_path.c_str(), image.cols, image.rows, 1,
                                        GdalTypeOf(image.depth()), create_options.List()));
  if (dataset == nullptr) fail("GDAL cannot create the file (does the directory exist?)");

  double geotransform[6] = {georef.east_min_m,  georef.cell_size_m, 0.0, georef.north_max_m, 0.0,
                            -georef.cell_size_m};
  if (dataset->SetGeoTransform(geotransform) != CE_None) fail("cannot set the geotransform");
  if (!georef.crs_wkt.empty() && dataset->SetSpatialRef(&srs) != CE_None) fail("cannot set CRS");
  GDALRasterBand* band = dataset->GetRasterBand(1);
  if (nodata.has_value() && band->SetNoDataValue(*nodata) != CE_None) {
    fail("cannot set the nodata value");
  }
  if (band->RasterIO(GF_Write, 0, 0, image.cols, image.rows, const_cast<uchar*>(image.data),
                     image.cols, image.rows, GdalTypeOf(image.depth()),
                     static_cast<GSpacing>(image.elemSize()), static_cast<GSpacing>(image.step),
                     nullptr) != CE_None) {
    fail("cannot write the pixels");
  }
  dataset.reset();  // GDALClose flushes; its errors are collected too
  if (errors.Failed()) fail("GDAL reported errors while writing");
}

}  // namespace

void WriteGeoTiff(const fs::path& path, const cv::Mat& image, const RasterGeoreference& georef,
                  std::optional<double> nodata) {
  CheckWritable(image, georef);
  RegisterGdalOnce();
  WriteFileAtomicallyWith(path, [&](const fs::path& temp_path) {
    WriteWithGdal(temp_path, path, image, georef, nodata);
    return true;
  });
}

cv::Mat ReadGeoTiff(const fs::path& path, RasterGeoreference* georef,
                    std::optional<double>* nodata) {
  RegisterGdalOnce();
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
