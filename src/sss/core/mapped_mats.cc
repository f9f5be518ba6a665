#include "sss/core/mapped_mats.h"

#include <sys/mman.h>

#include <cstdint>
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
  void* mapped = nullptr;
  if (WholeHugePages(total)) {
    // Whole huge pages, aligned: a mapping that starts or ends inside a 2 MiB stretch has that
    // stretch on 4 KiB pages (a 4.9 MiB image at any address: about half of it). Map one huge
    // page more, then unmap the unaligned head and the rest of the tail.
    const size_t length = MappingLength(total);
    void* raw = mmap(nullptr, length + kHugePageBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = (reinterpret_cast<uintptr_t>(raw) + kHugePageBytes - 1) & ~(kHugePageBytes - 1);
    const size_t head = start - reinterpret_cast<uintptr_t>(raw);
    if (head > 0) munmap(raw, head);
    munmap(reinterpret_cast<void*>(start + length), kHugePageBytes - head);  // head < 2 MiB: never empty
    mapped = reinterpret_cast<void*>(start);
    madvise(mapped, length, MADV_HUGEPAGE);  // advice: 4 KiB pages without THP
  } else {  // larger than huge pages may be (sparse), or smaller than one (no rounding up)
    mapped = mmap(nullptr, total, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
  }
  auto* u = new cv::UMatData(this);
  u->size = total;
  u->data = u->origdata = static_cast<uchar*>(mapped);
  return u;
}

bool MappedMats::WholeHugePages(size_t bytes) const { return bytes >= kHugePageBytes && bytes <= huge_max_bytes_; }

size_t MappedMats::MappingLength(size_t bytes) const {
  return WholeHugePages(bytes) ? (bytes + kHugePageBytes - 1) & ~(kHugePageBytes - 1) : bytes;
}

bool MappedMats::allocate(cv::UMatData* u, cv::AccessFlag /*flags*/, cv::UMatUsageFlags /*usage*/) const {
  return u != nullptr;
}

void MappedMats::deallocate(cv::UMatData* u) const {
  if (!u) return;
  if (u->origdata) munmap(u->origdata, MappingLength(u->size));
  delete u;
}

}  // namespace sss
