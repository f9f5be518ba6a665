#include "sss/core/lazy_zero.h"

#include "sss/core/mapped_mats.h"

namespace sss {

cv::MatAllocator* LazyZeroAllocator() {
  // Huge pages (one fault per 2 MiB instead of 512) where the whole matrix is small enough that
  // filling it entirely costs little: a sparse large grid stays on 4 KiB pages.
  static MappedMats allocator(/*min_bytes=*/1, kLazyZeroHugePageMaxBytes);
  return &allocator;
}

}  // namespace sss
