#pragma once
// The correspondences CSV schema: a header line, then one row per seabed point seen in two swaths,
//   swath_a,ping_a,bin_a,swath_b,ping_b,bin_b,x,y,z
// swath indices are integers; (ping, bin) are fractional waterfall pixels (row, column; pixel
// centres at integers, see sonar.h); (x, y, z) is the point in world NED, m. See docs/formats.md.

#include <filesystem>
#include <vector>

#include "sss/core/survey.h"
#include "sss/io/csv.h"

namespace sss::io {

struct CorrespondencesCsvOptions {
  // If >= 0, the number of swaths: a swath index >= it is an error. -1: any index >= 0.
  int expected_swaths = -1;
};

// The column names in written order.
const std::vector<std::string>& CorrespondencesCsvColumns();

// Atomic write; throws sss::InputError when `path` cannot be written.
void WriteCorrespondencesCsv(const std::filesystem::path& path,
                             const std::vector<Correspondence>& correspondences);

// Columns by header name in any order, extra columns ignored, all nine required, values finite.
// Violations throw sss::InputError naming the file and line. Pixel bounds are not checked here
// (they need the waterfalls; ReadSurvey checks them).
std::vector<Correspondence> ReadCorrespondencesCsv(const std::filesystem::path& path,
                                                   const CorrespondencesCsvOptions& options = {});
std::vector<Correspondence> ParseCorrespondencesCsv(const CsvTable& table,
                                                    const CorrespondencesCsvOptions& options = {});

}  // namespace sss::io
