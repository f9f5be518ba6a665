#include "sss/io/matches_csv.h"

#include <fmt/format.h>

#include "sss/core/error.h"
#include "sss/io/atomic_file.h"
#include "sss/io/csv.h"

namespace sss::io {
namespace {

const std::vector<std::string>& Columns() {
  static const std::vector<std::string> columns = {"swath_a", "ping_a", "bin_a", "swath_b",
                                                   "ping_b",  "bin_b",  "score"};
  return columns;
}

}  // namespace

void WriteMatchesCsv(const std::filesystem::path& path, const std::vector<PixelMatch>& matches) {
  CsvWriter w(Columns());
  for (const PixelMatch& m : matches)
    w.Add(m.swath_a).Add(m.ping_a).Add(m.bin_a).Add(m.swath_b).Add(m.ping_b).Add(m.bin_b).Add(m.score).EndRow();
  WriteFileAtomically(path, w.text());
}

std::vector<PixelMatch> ReadMatchesCsv(const std::filesystem::path& path, int expected_swaths) {
  const CsvTable table = CsvTable::Read(path);
  std::vector<int> col;
  for (const std::string& name : Columns()) col.push_back(table.RequireColumn(name));
  std::vector<PixelMatch> out;
  for (const CsvRow& row : table.rows()) {
    PixelMatch m{table.Int(row, col[0]), table.FiniteDouble(row, col[1]), table.FiniteDouble(row, col[2]),
                 table.Int(row, col[3]), table.FiniteDouble(row, col[4]), table.FiniteDouble(row, col[5]),
                 table.FiniteDouble(row, col[6])};
    for (int swath : {m.swath_a, m.swath_b})
      if (swath < 0 || (expected_swaths >= 0 && swath >= expected_swaths))
        throw InputError(path.string(), fmt::format("line {}", row.line),
                         fmt::format("unknown swath {} (the survey has {})", swath, expected_swaths));
    out.push_back(m);
  }
  return out;
}

}  // namespace sss::io
