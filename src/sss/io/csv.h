#pragma once
// A small CSV reader and writer for the numeric tables of the survey format (docs/formats.md).
//
// Dialect: comma-separated, first non-blank line is the header, no quoting (cells never contain
// commas), whitespace around cells is ignored, blank lines are skipped, "\n" or "\r\n" line ends.
// Numbers are written in the shortest form that parses back to the identical double.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace sss::io {

struct CsvRow {
  int line = 0;                    // 1-based line number in the file
  std::vector<std::string> cells;  // one per header column
};

class CsvTable {
 public:
  // Parses `text`; `file` names the source in error messages. Throws sss::InputError for a
  // missing header, duplicate column names or a row whose cell count differs from the header's.
  static CsvTable Parse(std::string_view text, std::string file);
  // Reads and parses `path`; a missing or unreadable file is an sss::InputError.
  static CsvTable Read(const std::filesystem::path& path);

  const std::string& file() const { return file_; }
  const std::vector<std::string>& header() const { return header_; }
  const std::vector<CsvRow>& rows() const { return rows_; }

  // Index of the column named `name`, or -1 when there is none.
  int FindColumn(std::string_view name) const;
  // Index of the column named `name`; throws InputError(file, "line <header>", ...) if absent.
  int RequireColumn(std::string_view name) const;

  // The cell of `row` in `column` as a finite double; NaN, inf and non-numbers are InputErrors
  // naming the line and the column ("column 'x': expected a number, got 'abc'").
  double FiniteDouble(const CsvRow& row, int column) const;
  // The cell as an int (decimal, no fraction).
  int Int(const CsvRow& row, int column) const;

 private:
  std::string file_;
  int header_line_ = 1;
  std::vector<std::string> header_;
  std::vector<CsvRow> rows_;
};

// Shortest decimal text that parses back (std::from_chars) to exactly `value`; "-0" for -0.0,
// "nan"/"inf"/"-inf" for non-finite values.
std::string FormatCsvNumber(double value);

// Builds CSV text row by row: `CsvWriter w({"a", "b"}); w.Add(1).Add(0.5).EndRow();`.
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<std::string>& header);

  CsvWriter& Add(double value);
  CsvWriter& Add(int value);
  // A text cell (a name or code: no commas, no line breaks; the dialect has no quoting).
  CsvWriter& AddText(std::string_view text);
  // Ends the current row; it must have exactly one cell per header column.
  void EndRow();

  const std::string& text() const { return text_; }

 private:
  void Separator();

  std::string text_;
  int num_columns_ = 0;
  int cells_in_row_ = 0;
};

}  // namespace sss::io
