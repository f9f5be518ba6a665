#pragma once
// Shared plumbing for the GDAL-backed writers and readers (GeoTIFF, GeoPackage): one driver
// registration, GDAL's error messages collected instead of printed, and datasets closed by RAII.

#include <gdal_priv.h>

#include <memory>
#include <string>
#include <vector>

namespace sss::io {

// GDALAllRegister and OpenCV's image codec registry, once per process (thread-safe). OpenCV builds
// its registry on the first imread / imencode / imwrite, and its GDAL decoder calls
// GDALAllRegister there too: two threads making those first calls at once crashed inside GDAL's
// registration (segfault in GDALRegister_WMS: `mosaic` of a JSF file, whose PNG and GeoTIFF are
// written on two threads, in about half of the runs). So every use of GDAL's drivers or of
// OpenCV's image codecs in the library calls this first.
void RegisterGdalAndCodecsOnce();

// Collects this thread's GDAL errors (CE_Failure and worse) while in scope instead of letting
// GDAL print them, so they end up in one sss::InputError.
class ScopedGdalErrors {
 public:
  ScopedGdalErrors();
  ~ScopedGdalErrors();
  ScopedGdalErrors(const ScopedGdalErrors&) = delete;
  ScopedGdalErrors& operator=(const ScopedGdalErrors&) = delete;

  bool Failed() const { return !messages_.empty(); }
  // `what`, followed by GDAL's messages when it reported any.
  std::string Describe(const std::string& what) const;

 private:
  static void CPL_STDCALL Handle(CPLErr level, CPLErrorNum number, const char* message);
  std::vector<std::string> messages_;
};

struct GdalDatasetCloser {
  void operator()(GDALDataset* dataset) const { GDALClose(GDALDataset::ToHandle(dataset)); }
};
// An open dataset, closed (and flushed) on destruction.
using GdalDatasetPtr = std::unique_ptr<GDALDataset, GdalDatasetCloser>;

}  // namespace sss::io
