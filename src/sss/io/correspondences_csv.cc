#include "sss/io/correspondences_csv.h"

#include <fmt/format.h>

#include "sss/core/error.h"
#include "sss/io/atomic_file.h"

namespace sss::io {
namespace {

int SwathIndex(const CsvTable& table, const CsvRow& row, int column,
               const CorrespondencesCsvOptions& options) {
  const int swath = table.Int(row, column);
  const std::string& name = table.header()[column];
  if (swath < 0) {
    throw InputError(table.file(), fmt::format("line {}", row.line),
                     fmt::format("column '{}': expected an index >= 0, got {}", name, swath));
  }
  if (options.expected_swaths >= 0 && swath >= options.expected_swaths) {
    throw InputError(table.file(), fmt::format("line {}", row.line),
                     fmt::format("column '{}': unknown swath {} (the survey has {})", name, swath,
                                 options.expected_swaths));
  }
  return swath;
}

}  // namespace

const std::vector<std::string>& CorrespondencesCsvColumns() {
  static const std::vector<std::string> columns = {
      "swath_a", "ping_a", "bin_a", "swath_b", "ping_b", "bin_b", "x", "y", "z"};
  return columns;
}

void WriteCorrespondencesCsv(const std::filesystem::path& path,
                             const std::vector<Correspondence>& correspondences) {
  CsvWriter writer(CorrespondencesCsvColumns());
  for (const Correspondence& c : correspondences) {
    writer.Add(c.swath_a).Add(c.ping_a).Add(c.bin_a);
    writer.Add(c.swath_b).Add(c.ping_b).Add(c.bin_b);
    for (int i = 0; i < 3; ++i) writer.Add(c.point_world_m[i]);
    writer.EndRow();
  }
  WriteFileAtomically(path, writer.text());
}

std::vector<Correspondence> ReadCorrespondencesCsv(const std::filesystem::path& path,
                                                   const CorrespondencesCsvOptions& options) {
  return ParseCorrespondencesCsv(CsvTable::Read(path), options);
}

std::vector<Correspondence> ParseCorrespondencesCsv(const CsvTable& table,
                                                    const CorrespondencesCsvOptions& options) {
  std::vector<int> columns;
  for (const std::string& name : CorrespondencesCsvColumns()) {
    columns.push_back(table.RequireColumn(name));
  }
  std::vector<Correspondence> correspondences;
  correspondences.reserve(table.rows().size());
  for (const CsvRow& row : table.rows()) {
    Correspondence c;
    c.swath_a = SwathIndex(table, row, columns[0], options);
    c.ping_a = table.FiniteDouble(row, columns[1]);
    c.bin_a = table.FiniteDouble(row, columns[2]);
    c.swath_b = SwathIndex(table, row, columns[3], options);
    c.ping_b = table.FiniteDouble(row, columns[4]);
    c.bin_b = table.FiniteDouble(row, columns[5]);
    c.point_world_m = {table.FiniteDouble(row, columns[6]), table.FiniteDouble(row, columns[7]),
                       table.FiniteDouble(row, columns[8])};
    correspondences.push_back(c);
  }
  return correspondences;
}

}  // namespace sss::io
