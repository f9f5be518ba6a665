#include "sss/core/lazy_zero.h"

#include <sys/mman.h>

#include <new>

namespace sss {
namespace {

// cv::MatAllocator over mmap/munmap: the kernel hands out zeroed pages on first touch.
class LazyZero final : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, cv::AccessFlag /*flags*/,
                         cv::UMatUsageFlags /*usage*/) const override {
    size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) {
      if (step) {
        if (data && step[i] != cv::Mat::AUTO_STEP) total = step[i];
        else step[i] = total;
      }
      total *= static_cast<size_t>(sizes[i]);
    }
    auto* u = new cv::UMatData(this);
    u->size = total;
    if (data) {  // a header over the caller's memory
      u->data = u->origdata = static_cast<uchar*>(data);
      u->flags |= cv::UMatData::USER_ALLOCATED;
      return u;
    }
    void* mapped = total == 0 ? nullptr : mmap(nullptr, total, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) {
      delete u;
      throw std::bad_alloc();
    }
    // Huge pages (one fault per 2 MiB instead of 512) where the whole matrix is small enough that
    // filling it entirely costs little: a sparse large grid stays on 4 KiB pages.
    if (mapped && total <= kLazyZeroHugePageMaxBytes) madvise(mapped, total, MADV_HUGEPAGE);
    u->data = u->origdata = static_cast<uchar*>(mapped);
    return u;
  }

  bool allocate(cv::UMatData* u, cv::AccessFlag /*flags*/, cv::UMatUsageFlags /*usage*/) const override {
    return u != nullptr;
  }

  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    if (!(u->flags & cv::UMatData::USER_ALLOCATED) && u->origdata) munmap(u->origdata, u->size);
    delete u;
  }
};

}  // namespace

cv::MatAllocator* LazyZeroAllocator() {
  static LazyZero allocator;
  return &allocator;
}

}  // namespace sss
