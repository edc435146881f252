#include "pickline/vision/runtime.hpp"

#include <opencv2/core.hpp>

namespace pickline::vision {

void set_thread_count(int threads) { cv::setNumThreads(threads <= 0 ? -1 : threads); }

}  // namespace pickline::vision
