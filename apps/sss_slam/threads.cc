#include <opencv2/core.hpp>

#include "commands.h"

namespace sss::app {

void BoundLibraryThreads(int threads) {
  if (threads > 0) cv::setNumThreads(threads);  // 1: OpenCV runs its loops on the calling thread
}

}  // namespace sss::app
