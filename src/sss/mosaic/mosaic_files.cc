#include "sss/mosaic/mosaic_files.h"

#include <cmath>
#include <memory>

#include "sss/io/image_file.h"
#include "sss/core/error.h"
#include "sss/core/parallel.h"
#include "sss/geo/local_frame.h"
#include "sss/io/geotiff.h"

namespace sss::mosaic {

namespace {

io::RasterGeoreference GeoreferenceOf(const Mosaic& m, const Survey& survey) {
  io::RasterGeoreference georef;
  georef.north_max_m = m.grid.north_max_m;
  georef.east_min_m = m.grid.east_min_m;
  georef.cell_size_m = m.grid.resolution_m;
  if (survey.origin) georef.crs_wkt = geo::LocalFrame(*survey.origin).CrsWkt();
  return georef;
}

}  // namespace

std::vector<MosaicFileTask> MosaicFileTasks(const std::string& base, const Mosaic& m, const Survey& survey,
                                            const io::GeoTiffOptions& tiff) {
  if (m.grid.rows <= 0 || m.grid.cols <= 0 || m.intensity.empty())
    throw InputError(survey.name, "mosaic",
                     "no usable pixel to draw: the masks cover every canonical pixel (see --nadir-mask, --outer-mask)");
  auto georef = std::make_shared<const io::RasterGeoreference>(GeoreferenceOf(m, survey));
  const Mosaic* mosaic = &m;
  io::GeoTiffOptions coverage_tiff = tiff;
  coverage_tiff.threads = 1;
  const int threads = tiff.threads;
  return {
      {base + ".tif", [=] { io::WriteGeoTiff(base + ".tif", mosaic->intensity, *georef, std::nan(""), tiff); }},
      {base + ".png", [=] { io::WriteImageFile(base + ".png", RenderMosaic(*mosaic, kOverviewMaxSizePx, threads)); }},
      {base + "_coverage.png", [=] { io::WriteImageFile(base + "_coverage.png", RenderCoverage(*mosaic)); }},
      {base + "_coverage.tif", [=] { io::WriteGeoTiff(base + "_coverage.tif", mosaic->coverage, *georef, std::nullopt, coverage_tiff); }}};
}

WrittenMosaic WriteMosaicFiles(const std::string& base, const Mosaic& m, const Survey& survey,
                               const io::GeoTiffOptions& tiff) {
  // The four files are independent: written `tiff.threads` at a time, the longest first.
  const std::vector<MosaicFileTask> tasks = MosaicFileTasks(base, m, survey, tiff);
  ParallelFor(0, static_cast<int>(tasks.size()), [&](int k) { tasks[k].write(); }, tiff.threads);
  WrittenMosaic out;
  out.has_crs = survey.origin.has_value();
  out.crs_description = out.has_crs ? "local transverse Mercator" : "no CRS";
  return out;
}

}  // namespace sss::mosaic
