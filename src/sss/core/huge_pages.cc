#include "sss/core/huge_pages.h"

#include <sys/mman.h>

#include <new>

namespace sss {
namespace {

// cv::MatAllocator: mmap + MADV_HUGEPAGE for large images, OpenCV's own for the rest.
class HugePages final : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override {
    size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) {
      if (step && data && step[i] != cv::Mat::AUTO_STEP) total = step[i];
      total *= static_cast<size_t>(sizes[i]);
    }
    if (data || total < kHugePageMinBytes)
      return cv::Mat::getStdAllocator()->allocate(dims, sizes, type, data, step, flags, usage);
    if (step)  // contiguous, as OpenCV's own allocator lays out a matrix it owns
      for (int i = dims - 1; i >= 0; --i)
        step[i] = i == dims - 1 ? CV_ELEM_SIZE(type) : step[i + 1] * static_cast<size_t>(sizes[i + 1]);
    void* mapped = mmap(nullptr, total, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    madvise(mapped, total, MADV_HUGEPAGE);  // advice only: without huge pages it stays 4 KiB pages
    auto* u = new cv::UMatData(this);
    u->size = total;
    u->data = u->origdata = static_cast<uchar*>(mapped);
    return u;
  }

  bool allocate(cv::UMatData* u, cv::AccessFlag /*flags*/, cv::UMatUsageFlags /*usage*/) const override {
    return u != nullptr;
  }

  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    if (u->origdata) munmap(u->origdata, u->size);
    delete u;
  }
};

}  // namespace

cv::MatAllocator* HugePageAllocator() {
  static HugePages allocator;
  return &allocator;
}

void UseHugePagesForLargeImages() { cv::Mat::setDefaultAllocator(HugePageAllocator()); }

}  // namespace sss
