#pragma once
// The allocator under LazyZeroAllocator() and HugePageAllocator() (internal to sss/core).
#include <cstddef>

#include <opencv2/core.hpp>

namespace sss {

// cv::MatAllocator over anonymous memory maps (mmap/munmap; the kernel hands out zeroed pages on
// first touch), each of 2 MiB to `huge_max_bytes` advised for transparent huge pages and mapped
// as whole 2 MiB pages on a 2 MiB boundary (so that all of it can be huge pages). Matrices
// below `min_bytes`, empty ones and headers over the caller's memory go to OpenCV's allocator.
class MappedMats final : public cv::MatAllocator {
 public:
  MappedMats(size_t min_bytes, size_t huge_max_bytes) : min_bytes_(min_bytes), huge_max_bytes_(huge_max_bytes) {}

  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override;
  bool allocate(cv::UMatData* u, cv::AccessFlag flags, cv::UMatUsageFlags usage) const override;
  void deallocate(cv::UMatData* u) const override;

  static constexpr size_t kHugePageBytes = size_t{2} << 20;

 private:
  bool WholeHugePages(size_t bytes) const;   // a matrix of `bytes` is mapped as whole, aligned huge pages
  size_t MappingLength(size_t bytes) const;  // of a matrix of `bytes`

  size_t min_bytes_, huge_max_bytes_;
};

}  // namespace sss
