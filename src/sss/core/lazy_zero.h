#pragma once
// Large images that cost memory only where they are written. A cv::Mat created with
// LazyZeroAllocator() gets its pixels from an anonymous memory map: every byte reads as zero, and
// a page (4 KiB; 2 MiB for matrices of 2 MiB up to kLazyZeroHugePageMaxBytes) becomes resident only when
// something is written to it (reading untouched pages
// maps the kernel's shared zero page). For grids much larger than the part that is drawn on,
// e.g. a mosaic of two survey blocks whose bounding box is half empty, or one whose swaths are
// drawn one at a time.
#include <cstddef>

#include <opencv2/core.hpp>

namespace sss {

// Matrices up to this size are advised for transparent huge pages (2 MiB: a page fault costs
// microseconds on a virtual machine, and a `paper` mosaic grid of 40 MiB takes 10 000 of them
// on 4 KiB pages). A matrix touched anywhere in a 2 MiB stretch then holds all of it, so larger
// ones, which may be sparse (a campaign's grid of two survey blocks), stay on 4 KiB pages: this
// bounds the memory a huge page can cost beyond what is written to 64 MiB per matrix.
constexpr size_t kLazyZeroHugePageMaxBytes = size_t{64} << 20;

// The allocator (one per process; Mats allocated with it may outlive any scope).
cv::MatAllocator* LazyZeroAllocator();

// A zero-filled rows x cols matrix of type T whose pages become resident on first write.
template <class T>
cv::Mat_<T> LazyZeroMat(int rows, int cols) {
  cv::Mat_<T> m;
  m.allocator = LazyZeroAllocator();
  m.create(rows, cols);
  return m;
}

}  // namespace sss
