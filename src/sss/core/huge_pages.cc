#include "sss/core/huge_pages.h"

#include <cstdint>

#include "sss/core/mapped_mats.h"

namespace sss {

cv::MatAllocator* HugePageAllocator() {
  static MappedMats allocator(kHugePageMinBytes, SIZE_MAX);
  return &allocator;
}

void UseHugePagesForLargeImages() { cv::Mat::setDefaultAllocator(HugePageAllocator()); }

}  // namespace sss
