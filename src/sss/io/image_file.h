#pragma once
// Raster images (8-bit renderings, previews) written as PNG or JPEG files.

#include <string>

#include <opencv2/core.hpp>

namespace sss::io {

// Writes a PNG/JPEG (by the extension; JPEG quality 90) atomically. Throws sss::InputError naming
// the path when the extension is neither or the file cannot be written.
void WriteImageFile(const std::string& path, const cv::Mat& image);

}  // namespace sss::io
