#include "sss/io/csv.h"

#include <fmt/format.h>

#include <cassert>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

#include "sss/core/error.h"

namespace sss::io {
namespace {

std::string_view Trim(std::string_view text) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string> SplitCells(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? line.size() : comma;
    cells.emplace_back(Trim(line.substr(start, end - start)));
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}

std::string Line(int line) { return fmt::format("line {}", line); }

}  // namespace

CsvTable CsvTable::Parse(std::string_view text, std::string file) {
  CsvTable table;
  table.file_ = std::move(file);
  bool have_header = false;
  int line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = Trim(text.substr(start, end - start));
    start = end + 1;
    ++line_number;
    if (line.empty()) continue;
    std::vector<std::string> cells = SplitCells(line);
    if (!have_header) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) {
          throw InputError(table.file_, Line(line_number),
                           fmt::format("header column {} has no name", i + 1));
        }
        for (std::size_t j = 0; j < i; ++j) {
          if (cells[j] == cells[i]) {
            throw InputError(table.file_, Line(line_number),
                             fmt::format("column '{}' appears twice in the header", cells[i]));
          }
        }
      }
      table.header_ = std::move(cells);
      table.header_line_ = line_number;
      have_header = true;
      continue;
    }
    if (cells.size() != table.header_.size()) {
      throw InputError(table.file_, Line(line_number),
                       fmt::format("expected {} cells (one per header column), got {}",
                                   table.header_.size(), cells.size()));
    }
    table.rows_.push_back(CsvRow{line_number, std::move(cells)});
  }
  if (!have_header) throw InputError(table.file_, "", "empty file: expected a CSV header line");
  return table;
}

CsvTable CsvTable::Read(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(path.string(), "", "missing file (or not a regular file)");
  }
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream content;
  content << stream.rdbuf();
  if (!stream) throw InputError(path.string(), "", "cannot read file");
  return Parse(content.str(), path.string());
}

int CsvTable::FindColumn(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::RequireColumn(std::string_view name) const {
  const int column = FindColumn(name);
  if (column < 0) {
    throw InputError(file_, Line(header_line_),
                     fmt::format("missing column '{}' in the header", name));
  }
  return column;
}

double CsvTable::FiniteDouble(const CsvRow& row, int column) const {
  assert(column >= 0 && column < static_cast<int>(row.cells.size()));
  const std::string& cell = row.cells[column];
  double value = 0.0;
  const char* end = cell.data() + cell.size();
  const auto [ptr, error] = std::from_chars(cell.data(), end, value);
  if (error != std::errc() || ptr != end) {
    throw InputError(
        file_, Line(row.line),
        fmt::format("column '{}': expected a number, got '{}'", header_[column], cell));
  }
  if (!std::isfinite(value)) {
    throw InputError(
        file_, Line(row.line),
        fmt::format("column '{}': expected a finite number, got '{}'", header_[column], cell));
  }
  return value;
}

int CsvTable::Int(const CsvRow& row, int column) const {
  assert(column >= 0 && column < static_cast<int>(row.cells.size()));
  const std::string& cell = row.cells[column];
  int value = 0;
  const char* end = cell.data() + cell.size();
  const auto [ptr, error] = std::from_chars(cell.data(), end, value);
  if (error != std::errc() || ptr != end) {
    throw InputError(
        file_, Line(row.line),
        fmt::format("column '{}': expected an integer, got '{}'", header_[column], cell));
  }
  return value;
}

std::string FormatCsvNumber(double value) {
  char buffer[64];
  const auto [ptr, error] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  assert(error == std::errc());
  return std::string(buffer, ptr);
}

CsvWriter::CsvWriter(const std::vector<std::string>& header)
    : num_columns_(static_cast<int>(header.size())) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i > 0) text_ += ',';
    text_ += header[i];
  }
  text_ += '\n';
}

void CsvWriter::Separator() {
  if (cells_in_row_ > 0) text_ += ',';
  ++cells_in_row_;
}

CsvWriter& CsvWriter::Add(double value) {
  Separator();
  text_ += FormatCsvNumber(value);
  return *this;
}

CsvWriter& CsvWriter::Add(int value) {
  Separator();
  text_ += std::to_string(value);
  return *this;
}

CsvWriter& CsvWriter::AddText(std::string_view text) {
  assert(text.find_first_of(",\n\r") == std::string_view::npos);
  Separator();
  text_ += text;
  return *this;
}

void CsvWriter::EndRow() {
  assert(cells_in_row_ == num_columns_);
  text_ += '\n';
  cells_in_row_ = 0;
}

}  // namespace sss::io
