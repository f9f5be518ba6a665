#include "sss/core/mapped_mats.h"

#include <sys/mman.h>

#include <new>

namespace sss {

cv::UMatData* MappedMats::allocate(int dims, const int* sizes, int type, void* data, size_t* step,
                                   cv::AccessFlag flags, cv::UMatUsageFlags usage) const {
  size_t total = CV_ELEM_SIZE(type);
  for (int i = dims - 1; i >= 0; --i) total *= static_cast<size_t>(sizes[i]);
  if (data || total == 0 || total < min_bytes_)
    return cv::Mat::getStdAllocator()->allocate(dims, sizes, type, data, step, flags, usage);
  if (step)  // contiguous, as OpenCV's own allocator lays out a matrix it owns
    for (int i = dims - 1; i >= 0; --i)
      step[i] = i == dims - 1 ? CV_ELEM_SIZE(type) : step[i + 1] * static_cast<size_t>(sizes[i + 1]);
  void* mapped = mmap(nullptr, total, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapped == MAP_FAILED) throw std::bad_alloc();
  if (total <= huge_max_bytes_) madvise(mapped, total, MADV_HUGEPAGE);  // advice: 4 KiB pages without THP
  auto* u = new cv::UMatData(this);
  u->size = total;
  u->data = u->origdata = static_cast<uchar*>(mapped);
  return u;
}

bool MappedMats::allocate(cv::UMatData* u, cv::AccessFlag /*flags*/, cv::UMatUsageFlags /*usage*/) const {
  return u != nullptr;
}

void MappedMats::deallocate(cv::UMatData* u) const {
  if (!u) return;
  if (u->origdata) munmap(u->origdata, u->size);
  delete u;
}

}  // namespace sss
