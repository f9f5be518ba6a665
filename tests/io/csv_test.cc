#include "sss/io/csv.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <thread>

#include "io_test_util.h"
#include "sss/io/atomic_file.h"

namespace sss::io {
namespace {

using testing::Contains;
using testing::InputErrorMessage;

double ParseBack(const std::string& text) {
  double value = 0.0;
  const auto [ptr, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  EXPECT_EQ(error, std::errc()) << text;
  EXPECT_EQ(ptr, text.data() + text.size()) << text;
  return value;
}

TEST(CsvNumberTest, AwkwardDoublesRoundTripBitExactly) {
  const double values[] = {0.1,
                           1e-300,
                           -0.0,
                           123456789.123456789,
                           1.0 / 3.0,
                           -2.5e-17,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(),
                           std::numeric_limits<double>::epsilon()};
  for (const double value : values) {
    const double back = ParseBack(FormatCsvNumber(value));
    EXPECT_EQ(0, std::memcmp(&value, &back, sizeof(double))) << FormatCsvNumber(value);
  }
}

TEST(CsvNumberTest, RandomBitPatternsRoundTrip) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t bits = rng();
    double value;
    std::memcpy(&value, &bits, sizeof(value));
    if (!std::isfinite(value)) continue;
    const double back = ParseBack(FormatCsvNumber(value));
    ASSERT_EQ(0, std::memcmp(&value, &back, sizeof(double))) << FormatCsvNumber(value);
  }
}

TEST(CsvNumberTest, ShortestText) {
  EXPECT_EQ(FormatCsvNumber(0.1), "0.1");
  EXPECT_EQ(FormatCsvNumber(-0.0), "-0");
  EXPECT_EQ(FormatCsvNumber(1e-300), "1e-300");
  EXPECT_EQ(FormatCsvNumber(12.5), "12.5");
}

TEST(CsvTableTest, ParsesHeaderRowsAndLineNumbers) {
  const CsvTable table = CsvTable::Parse("a, b ,c\r\n1,2,3\r\n\n 4 ,5,6\n", "t.csv");
  ASSERT_EQ(table.header(), (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(table.rows().size(), 2u);
  EXPECT_EQ(table.rows()[0].line, 2);
  EXPECT_EQ(table.rows()[1].line, 4);
  EXPECT_EQ(table.FindColumn("c"), 2);
  EXPECT_EQ(table.FindColumn("d"), -1);
  EXPECT_EQ(table.FiniteDouble(table.rows()[1], 0), 4.0);
  EXPECT_EQ(table.Int(table.rows()[1], 2), 6);
}

TEST(CsvTableTest, BadCellsNameFileLineAndColumn) {
  const CsvTable table = CsvTable::Parse("x,n\n1,2\nabc,2.5\nnan,3\n", "t.csv");
  const std::string bad = InputErrorMessage([&] { table.FiniteDouble(table.rows()[1], 0); });
  EXPECT_EQ(bad, "t.csv: line 3: column 'x': expected a number, got 'abc'");
  EXPECT_TRUE(Contains(InputErrorMessage([&] { table.FiniteDouble(table.rows()[2], 0); }),
                       "t.csv: line 4: column 'x': expected a finite number, got 'nan'"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { table.Int(table.rows()[1], 1); }),
                       "t.csv: line 3: column 'n': expected an integer, got '2.5'"));
  EXPECT_TRUE(Contains(InputErrorMessage([&] { table.RequireColumn("y"); }),
                       "t.csv: line 1: missing column 'y'"));
}

TEST(CsvTableTest, MalformedTablesAreInputErrors) {
  EXPECT_TRUE(Contains(InputErrorMessage([] { CsvTable::Parse("a,b\n1,2,3\n", "t.csv"); }),
                       "t.csv: line 2: expected 2 cells"));
  EXPECT_TRUE(Contains(InputErrorMessage([] { CsvTable::Parse("a,a\n", "t.csv"); }),
                       "column 'a' appears twice"));
  EXPECT_TRUE(
      Contains(InputErrorMessage([] { CsvTable::Parse("\n\n", "t.csv"); }), "t.csv: empty file"));
  EXPECT_TRUE(Contains(InputErrorMessage([] { CsvTable::Read("/nonexistent/t.csv"); }),
                       "/nonexistent/t.csv: missing file"));
}

TEST(CsvWriterTest, WritesHeaderAndRows) {
  CsvWriter writer({"i", "v"});
  writer.Add(3).Add(0.1).EndRow();
  writer.Add(-1).Add(-0.0).EndRow();
  EXPECT_EQ(writer.text(), "i,v\n3,0.1\n-1,-0\n");
}

TEST(AtomicFileIoTest, WritesAndReplacesWithoutLeftovers) {
  const testing::ScratchDir scratch;
  const auto path = scratch.path() / "a.txt";
  WriteFileAtomically(path, "first");
  WriteFileAtomically(path, "second");
  EXPECT_EQ(testing::ReadText(path), "second");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(scratch.path())) {
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(AtomicFileIoTest, UnwritableDirectoryIsInputErrorNamingThePath) {
  const testing::ScratchDir scratch;
  const auto path = scratch.path() / "missing_dir" / "a.txt";
  const std::string message = InputErrorMessage([&] { WriteFileAtomically(path, "x"); });
  EXPECT_TRUE(Contains(message, path.string() + ": cannot create file"));
  EXPECT_FALSE(Contains(message, ".tmp-"));
}

TEST(AtomicFileIoTest, FailedCallbackLeavesOldFileAndNoTemp) {
  const testing::ScratchDir scratch;
  const auto path = scratch.path() / "a.tif";
  WriteFileAtomically(path, "old");
  std::filesystem::path seen;
  const std::string message = InputErrorMessage([&] {
    WriteFileAtomicallyWith(path, [&](const std::filesystem::path& temp_path) {
      seen = temp_path;
      testing::WriteText(temp_path, "half");
      return false;
    });
  });
  EXPECT_TRUE(Contains(message, path.string()));
  EXPECT_EQ(seen.extension(), ".tif");
  EXPECT_EQ(seen.parent_path(), scratch.path());
  EXPECT_FALSE(std::filesystem::exists(seen));
  EXPECT_EQ(testing::ReadText(path), "old");
}

TEST(AtomicFileIoTest, DeferredFlushHoldsTheFilesUnderItsFolderUntilFlush) {
  for (const bool on_a_thread : {true, false}) {  // flushed as written, or all by Flush()
    SCOPED_TRACE(on_a_thread ? "flushed on a thread" : "flushed by Flush");
    const testing::ScratchDir scratch;
    namespace fs = std::filesystem;
    fs::create_directories(scratch.path() / "run" / "sub");
    fs::create_directories(scratch.path() / "runs");  // a sibling whose name starts the same
    {
      DeferredFlush flush(scratch.path() / "run" / "", on_a_thread);  // a trailing separator names the same folder
      WriteFileAtomically(scratch.path() / "run" / "a.csv", "a");
      WriteFileAtomicallyWith(scratch.path() / "run" / "sub" / "b.tif", [](const fs::path& temp) {
        testing::WriteText(temp, "b");
        return true;
      });
      WriteFileAtomically(scratch.path() / "runs" / "c.csv", "c");  // outside: flushed at once
      WriteFileAtomically(scratch.path() / "d.csv", "d");
      EXPECT_EQ(flush.Pending(), 2u);
      // Written from another thread too.
      std::thread([&] { WriteFileAtomically(scratch.path() / "run" / "e.csv", "e"); }).join();
      EXPECT_EQ(flush.Pending(), 3u);
      EXPECT_EQ(testing::ReadText(scratch.path() / "run" / "sub" / "b.tif"), "b");  // renamed into place already
      flush.Flush();
      EXPECT_EQ(flush.Pending(), 0u);
      WriteFileAtomically(scratch.path() / "run" / "a.csv", "again");
      EXPECT_EQ(flush.Pending(), 1u);
      fs::remove(scratch.path() / "run" / "a.csv");  // a file gone before Flush: an error naming it
      const std::string message = InputErrorMessage([&] { flush.Flush(); });
      EXPECT_TRUE(Contains(message, (scratch.path() / "run" / "a.csv").string() + ": cannot reopen to flush"));
    }
    DeferredFlush other(scratch.path() / "elsewhere");
    WriteFileAtomically(scratch.path() / "run" / "f.csv", "f");  // the scope above has ended
    EXPECT_EQ(other.Pending(), 0u);
    EXPECT_EQ(testing::ReadText(scratch.path() / "run" / "f.csv"), "f");
  }
}

}  // namespace
}  // namespace sss::io
