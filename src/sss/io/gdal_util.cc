#include "sss/io/gdal_util.h"

#include <opencv2/imgcodecs.hpp>

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <mutex>

namespace sss::io {

namespace {
constexpr GIntBig kGdalCacheBytes = GIntBig{64} << 20;  // 64 MiB
}  // namespace

void RegisterGdalAndCodecsOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    GDALAllRegister();
    cv::haveImageWriter(".png");  // builds OpenCV's codec registry (GDALAllRegister again, here)
    // GDAL's block cache defaults to 5 % of the RAM and holds every block written until the file
    // is closed, i.e. a whole mosaic per GeoTIFF; our rasters are read and written in one
    // RasterIO each, so a small cache is as fast. GDAL_CACHEMAX, when set, still decides.
    if (CPLGetConfigOption("GDAL_CACHEMAX", nullptr) == nullptr) GDALSetCacheMax64(kGdalCacheBytes);
  });
}

ScopedGdalErrors::ScopedGdalErrors() {
  CPLErrorReset();
  CPLPushErrorHandlerEx(&ScopedGdalErrors::Handle, this);
}

ScopedGdalErrors::~ScopedGdalErrors() { CPLPopErrorHandler(); }

std::string ScopedGdalErrors::Describe(const std::string& what) const {
  return messages_.empty() ? what : fmt::format("{} ({})", what, fmt::join(messages_, "; "));
}

void CPL_STDCALL ScopedGdalErrors::Handle(CPLErr level, CPLErrorNum, const char* message) {
  auto* self = static_cast<ScopedGdalErrors*>(CPLGetErrorHandlerUserData());
  if (self != nullptr && level >= CE_Failure && message != nullptr) {
    self->messages_.emplace_back(message);
  }
}

}  // namespace sss::io
