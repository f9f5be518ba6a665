#include "sss/io/image_file.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "sss/core/error.h"
#include "sss/io/atomic_file.h"
#include "sss/io/gdal_util.h"

namespace sss::io {

void WriteImageFile(const std::string& path_string, const cv::Mat& image) {
  const std::filesystem::path path(path_string);
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  if (extension != ".png" && extension != ".jpg" && extension != ".jpeg")
    throw InputError(path.string(), "--out", "expected a .png or .jpg file name");
  std::vector<uchar> buffer;
  RegisterGdalAndCodecsOnce();
  if (!cv::imencode(extension, image, buffer, {cv::IMWRITE_JPEG_QUALITY, 90}))
    throw std::runtime_error("cannot encode " + path.string());
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(buffer.data()), buffer.size()));
}

}  // namespace sss::io
