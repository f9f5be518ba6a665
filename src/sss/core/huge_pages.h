#pragma once
// Large images on transparent huge pages. Every fresh page of an image costs a page fault on
// first write; on a virtual machine a fault costs microseconds, and a `paper` run writes about
// 0.8 GiB of fresh images (waterfalls, canonical images, mosaics: 200 000 faults of 4 KiB,
// measured 9 % of its CPU time). An image of at least kHugePageMinBytes gets its pixels from an
// anonymous memory map advised for huge pages (MADV_HUGEPAGE: one fault per 2 MiB where the
// kernel's transparent_hugepage setting is `madvise` or `always`; no effect where it is `never`).
// Smaller images keep OpenCV's allocator. Peak memory grows by at most 2 MiB per large image.
#include <cstddef>

#include <opencv2/core.hpp>

namespace sss {

constexpr size_t kHugePageMinBytes = size_t{4} << 20;  // 4 MiB

// The allocator (one per process; Mats allocated with it may outlive any scope).
cv::MatAllocator* HugePageAllocator();

// Makes HugePageAllocator() the default of every cv::Mat created from now on (process-wide:
// for applications, e.g. the CLI's main; a library must not change it behind its caller).
void UseHugePagesForLargeImages();

}  // namespace sss
