#include "sss/io/fixes_csv.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "sss/core/error.h"
#include "sss/io/csv.h"

namespace sss::io {
namespace {

std::string Line(int line) { return fmt::format("line {}", line); }

}  // namespace

std::vector<PositionFix> ReadFixesCsv(const std::filesystem::path& path, const geo::LocalFrame* frame,
                                      const geo::ProjectedToGeodetic* projected) {
  const CsvTable table = CsvTable::Read(path);
  const bool geodetic = table.FindColumn("latitude") >= 0 || table.FindColumn("longitude") >= 0;
  const bool grid = table.FindColumn("easting") >= 0 || table.FindColumn("northing") >= 0;
  if (geodetic == grid)
    throw InputError(table.file(), "header",
                     "expected the columns time,latitude,longitude,sigma_m or time,easting,northing,sigma_m");
  const int time = table.RequireColumn("time");
  const int a = table.RequireColumn(geodetic ? "latitude" : "easting");
  const int b = table.RequireColumn(geodetic ? "longitude" : "northing");
  const int sigma = table.RequireColumn("sigma_m");
  const int source = table.FindColumn("source");
  if (table.rows().empty())
    throw InputError(table.file(), "", "no fixes: expected a header and at least one row");
  if (!frame)
    throw InputError(table.file(), "",
                     "the survey has no geodetic origin (survey.json 'origin'), so its fixes cannot be placed");
  if (grid && !projected)
    throw InputError(table.file(), "header", "easting/northing fixes need their CRS: give --crs (e.g. EPSG:32632)");
  std::vector<PositionFix> fixes;
  fixes.reserve(table.rows().size());
  for (const CsvRow& row : table.rows()) {
    PositionFix f;
    f.time_s = table.FiniteDouble(row, time);
    const double va = table.FiniteDouble(row, a), vb = table.FiniteDouble(row, b);
    f.sigma_m = table.FiniteDouble(row, sigma);
    if (!(f.sigma_m > 0.0))
      throw InputError(table.file(), Line(row.line), fmt::format("column 'sigma_m': expected a number > 0, got {}", f.sigma_m));
    double latitude = va, longitude = vb;
    if (grid) {
      try {
        const Eigen::Vector2d ll = projected->LatLon(va, vb);
        latitude = ll.x(), longitude = ll.y();
      } catch (const std::exception& e) {
        throw InputError(table.file(), Line(row.line), fmt::format("easting {} northing {}: {}", va, vb, e.what()));
      }
    } else if (std::abs(latitude) > 90.0 || std::abs(longitude) > 180.0) {
      throw InputError(table.file(), Line(row.line),
                       fmt::format("expected latitude in [-90, 90] and longitude in [-180, 180] degrees, got {}, {}",
                                   latitude, longitude));
    }
    try {
      f.position_m = frame->ToWorld(latitude, longitude, frame->origin().height_m).head<2>();
    } catch (const std::exception& e) {
      throw InputError(table.file(), Line(row.line), e.what());
    }
    if (source >= 0) f.source = row.cells[source];
    f.file = table.file();
    f.line = row.line;
    fixes.push_back(std::move(f));
  }
  std::stable_sort(fixes.begin(), fixes.end(),
                   [](const PositionFix& x, const PositionFix& y) { return x.time_s < y.time_s; });
  return fixes;
}

std::string FixesCsvText(const std::vector<PositionFix>& fixes, const geo::LocalFrame& frame) {
  const bool sources = std::any_of(fixes.begin(), fixes.end(), [](const PositionFix& f) { return !f.source.empty(); });
  std::vector<std::string> header = {"time", "latitude", "longitude", "sigma_m"};
  if (sources) header.push_back("source");
  std::string text = fmt::format("{}\n", fmt::join(header, ","));
  for (const PositionFix& f : fixes) {
    const GeodeticOrigin g = frame.ToGeodetic(Eigen::Vector3d(f.position_m.x(), f.position_m.y(), 0.0));
    text += fmt::format("{},{:.10f},{:.10f},{}", FormatCsvNumber(f.time_s), g.latitude_deg, g.longitude_deg,
                        FormatCsvNumber(f.sigma_m));
    if (sources) text += "," + f.source;
    text += "\n";
  }
  return text;
}

}  // namespace sss::io
