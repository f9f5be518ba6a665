// HugePageAllocator: large images on their own huge-page-advised maps, small ones as OpenCV's.
#include "sss/core/huge_pages.h"

#include <cstdint>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace sss {
namespace {

// Anonymous huge pages of this process, KiB (/proc/self/smaps_rollup); -1 when unknown.
long AnonHugeKib() {
  std::ifstream in("/proc/self/smaps_rollup");
  std::string key;
  long value = -1;
  while (in >> key) {
    if (key == "AnonHugePages:") {
      in >> value;
      return value;
    }
    in.ignore(1 << 20, '\n');
  }
  return -1;
}

bool TransparentHugePagesOn() {
  std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  std::getline(in, line);
  return line.find("[never]") == std::string::npos && !line.empty();
}

TEST(HugePagesTest, LargeImagesAreOwnMapsSmallOnesOpenCvs) {
  cv::Mat_<float> large;
  large.allocator = HugePageAllocator();
  large.create(2048, 1024);  // 8 MiB
  ASSERT_TRUE(large.isContinuous());
  EXPECT_EQ(large.step[0], 1024 * sizeof(float));
  EXPECT_EQ(large.u->currAllocator, HugePageAllocator());
  large.setTo(1.5f);
  EXPECT_EQ(large(2047, 1023), 1.5f);
  EXPECT_EQ(cv::sum(large)[0], 1.5 * 2048 * 1024);

  cv::Mat_<float> small;
  small.allocator = HugePageAllocator();
  small.create(100, 100);
  EXPECT_EQ(small.u->currAllocator, cv::Mat::getStdAllocator());

  // A clone of a large image and a header over it behave as ordinary matrices.
  const cv::Mat_<float> copy = large.clone();
  EXPECT_EQ(copy(1000, 10), 1.5f);
  cv::Mat_<float> view = large.rowRange(10, 20);
  large.release();
  EXPECT_EQ(view(9, 1023), 1.5f);  // the pixels live while a header holds them
}

TEST(HugePagesTest, TheDefaultAllocatorPutsLargeImagesOnHugePages) {
  cv::MatAllocator* const before = cv::Mat::getDefaultAllocator();
  UseHugePagesForLargeImages();
  const long huge_before = AnonHugeKib();
  {
    cv::Mat_<uchar> image(8192, 4096, uchar{7});  // 32 MiB, written
    EXPECT_EQ(image.u->currAllocator, HugePageAllocator());
    EXPECT_EQ(image(8191, 4095), 7);
    if (TransparentHugePagesOn() && huge_before >= 0) {
      // At least one 2 MiB page (usually all 16; fewer where the kernel finds memory fragmented).
      EXPECT_GE(AnonHugeKib() - huge_before, 2 * 1024);
    }
  }
  cv::Mat::setDefaultAllocator(before);
}

TEST(HugePagesTest, MapsAreWholeAlignedHugePages) {
  // 4.9 MiB, the size of a `paper` matching image in float: mapped on a 2 MiB boundary (so that
  // the kernel can back all of it with huge pages), every byte usable, and freed again.
  for (int round = 0; round < 3; ++round) {
    cv::Mat_<float> image;
    image.allocator = HugePageAllocator();
    image.create(1865, 652 + round);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(image.data) % (uintptr_t{2} << 20), 0u);
    EXPECT_EQ(image.u->size, image.total() * sizeof(float));
    image.setTo(2.0f);
    EXPECT_EQ(image(1864, 651 + round), 2.0f);
    EXPECT_EQ(cv::sum(image)[0], 2.0 * image.total());
  }
  if (TransparentHugePagesOn()) {
    const long huge_before = AnonHugeKib();
    cv::Mat_<uchar> image;
    image.allocator = HugePageAllocator();
    image.create(3 * 1024 + 1, 2048);  // 6 MiB + 2 KiB: four huge pages, all usable as such
    image.setTo(uchar{1});
    if (huge_before >= 0) {
      EXPECT_GE(AnonHugeKib() - huge_before, 2 * 1024);
    }
  }
}

}  // namespace
}  // namespace sss
