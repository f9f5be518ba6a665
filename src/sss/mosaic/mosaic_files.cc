#include "sss/mosaic/mosaic_files.h"

#include <cmath>

#include "sss/io/image_file.h"
#include "sss/core/error.h"
#include "sss/core/parallel.h"
#include "sss/geo/local_frame.h"
#include "sss/io/geotiff.h"

namespace sss::mosaic {

WrittenMosaic WriteMosaicFiles(const std::string& base, const Mosaic& m, const Survey& survey, int threads) {
  if (m.grid.rows <= 0 || m.grid.cols <= 0 || m.intensity.empty())
    throw InputError(survey.name, "mosaic",
                     "no usable pixel to draw: the masks cover every canonical pixel (see --nadir-mask, --outer-mask)");
  io::RasterGeoreference georef;
  georef.north_max_m = m.grid.north_max_m;
  georef.east_min_m = m.grid.east_min_m;
  georef.cell_size_m = m.grid.resolution_m;
  if (survey.origin) georef.crs_wkt = geo::LocalFrame(*survey.origin).CrsWkt();
  // The four files are independent: written `threads` at a time, the longest first (the float
  // GeoTIFF's DEFLATE takes about as long as the other three together).
  ParallelFor(0, 4, [&](int file) {
    switch (file) {
      case 0:
        io::WriteGeoTiff(base + ".tif", m.intensity, georef, std::nan(""));
        break;
      case 1:
        io::WriteImageFile(base + ".png", RenderMosaic(m, kOverviewMaxSizePx, threads));
        break;
      case 2:
        io::WriteImageFile(base + "_coverage.png", RenderCoverage(m));
        break;
      default:
        io::WriteGeoTiff(base + "_coverage.tif", m.coverage, georef, std::nullopt);
    }
  }, threads);
  WrittenMosaic out;
  out.has_crs = !georef.crs_wkt.empty();
  out.crs_description = out.has_crs ? "local transverse Mercator" : "no CRS";
  return out;
}

}  // namespace sss::mosaic
