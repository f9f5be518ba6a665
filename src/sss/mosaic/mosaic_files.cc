#include "sss/mosaic/mosaic_files.h"

#include <cmath>
#include <functional>
#include <memory>

#include "sss/io/image_file.h"
#include "sss/core/error.h"
#include "sss/core/parallel.h"
#include "sss/geo/local_frame.h"
#include "sss/io/geotiff.h"
#include "sss/mosaic/overview.h"

namespace sss::mosaic {

namespace {

io::RasterGeoreference GeoreferenceOf(const GroundGrid& grid, const Survey& survey) {
  io::RasterGeoreference georef;
  georef.north_max_m = grid.north_max_m;
  georef.east_min_m = grid.east_min_m;
  georef.cell_size_m = grid.resolution_m;
  if (survey.origin) georef.crs_wkt = geo::LocalFrame(*survey.origin).CrsWkt();
  return georef;
}

InputError NoPixel(const Survey& survey) {
  return InputError(survey.name, "mosaic",
                    "no usable pixel to draw: the masks cover every canonical pixel (see --nadir-mask, --outer-mask)");
}

WrittenMosaic Written(const Survey& survey) {
  WrittenMosaic out;
  out.has_crs = survey.origin.has_value();
  out.crs_description = out.has_crs ? "local transverse Mercator" : "no CRS";
  return out;
}

}  // namespace

std::vector<MosaicFileTask> MosaicFileTasks(const std::string& base, const Mosaic& m, const Survey& survey,
                                            const io::GeoTiffOptions& tiff) {
  if (m.grid.rows <= 0 || m.grid.cols <= 0 || m.intensity.empty()) throw NoPixel(survey);
  auto georef = std::make_shared<const io::RasterGeoreference>(GeoreferenceOf(m.grid, survey));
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
  return Written(survey);
}

StreamedMosaic StreamMosaicFiles(const std::string& base, const SwathSource& swaths,
                                 const std::vector<image::SwathGeoreference>& georeferences,
                                 const MosaicOptions& options, const Survey& survey, const io::GeoTiffOptions& tiff,
                                 const std::function<void(int rows_done, int rows)>& band_drawn) {
  const GroundGrid grid = MosaicGrid(swaths, georeferences, options);
  if (grid.rows <= 0 || grid.cols <= 0) throw NoPixel(survey);
  const io::RasterGeoreference georef = GeoreferenceOf(grid, survey);
  io::GeoTiffOptions coverage_tiff = tiff;
  coverage_tiff.threads = 1;
  io::GeoTiffWriter intensity(base + ".tif", grid.rows, grid.cols, CV_32FC1, georef, std::nan(""), tiff);
  io::GeoTiffWriter coverage(base + "_coverage.tif", grid.rows, grid.cols, CV_8UC1, georef, std::nullopt, coverage_tiff);
  Overviews overviews(grid, kOverviewMaxSizePx, tiff.threads);
  StreamedMosaic out;
  out.mosaic = DrawMosaicInBands(swaths, georeferences, options, [&](const MosaicBand& band) {
    intensity.Append(band.intensity);
    coverage.Append(band.coverage);
    overviews.Add(band);
    if (band_drawn) band_drawn(band.row0 + band.intensity.rows, grid.rows);
  });
  intensity.Finish();
  coverage.Finish();
  io::WriteImageFile(base + ".png", overviews.RenderMosaic());
  io::WriteImageFile(base + "_coverage.png", overviews.RenderCoverage());
  out.written = Written(survey);
  return out;
}

}  // namespace sss::mosaic
