// LazyZeroMat: zero everywhere, memory only where written.
#include "sss/core/lazy_zero.h"

#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>

namespace sss {
namespace {

double ResidentMib() {
  std::ifstream statm("/proc/self/statm");
  double total = 0.0, resident = 0.0;
  statm >> total >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

TEST(LazyZeroTest, ReadsAsZeroAndTakesMemoryOnlyWhereWritten) {
  const double before = ResidentMib();
  {
    // 512 MiB of floats.
    cv::Mat_<float> m = LazyZeroMat<float>(16384, 8192);
    ASSERT_EQ(m.rows, 16384);
    ASSERT_EQ(m.cols, 8192);
    ASSERT_TRUE(m.isContinuous());
    double sum = 0.0;
    for (int r = 0; r < m.rows; r += 97)
      for (int c = 0; c < m.cols; c += 61) sum += m(r, c);
    EXPECT_EQ(sum, 0.0);
    // Reading left it unmapped; writing 1024 rows (32 MiB) maps those.
    EXPECT_LT(ResidentMib() - before, 64.0);
    m.rowRange(1000, 2024).setTo(2.5f);
    EXPECT_GT(ResidentMib() - before, 30.0);
    EXPECT_LT(ResidentMib() - before, 64.0 + 32.0);
    EXPECT_EQ(m(999, 5), 0.0f);
    EXPECT_EQ(m(1000, 5), 2.5f);
    // A copy of the header shares the pixels; a clone is an ordinary matrix.
    cv::Mat_<float> shared = m;
    shared(0, 0) = 7.0f;
    EXPECT_EQ(m(0, 0), 7.0f);
    const cv::Mat_<float> cloned = m.rowRange(0, 4).clone();
    EXPECT_EQ(cloned(0, 0), 7.0f);
    EXPECT_EQ(cloned.allocator, nullptr);
  }
  // Released with its last header: the memory is back.
  EXPECT_LT(ResidentMib() - before, 16.0);
}

TEST(LazyZeroTest, OtherTypesAndEmpty) {
  cv::Mat_<uint16_t> u = LazyZeroMat<uint16_t>(3, 5);
  EXPECT_EQ(cv::countNonZero(u), 0);
  u(2, 4) = 65535;
  EXPECT_EQ(cv::countNonZero(u), 1);
  cv::Mat_<uchar> empty = LazyZeroMat<uchar>(0, 0);
  EXPECT_TRUE(empty.empty());
}

}  // namespace
}  // namespace sss
