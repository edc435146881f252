#pragma once
// Test-side checkerboard images with a known mapping board [mm] -> image [px] (a homography, and
// optionally a lens: pinhole + OpenCV distortion), so that the expected corner positions come from
// the drawing, not from the corner detector.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

namespace pickline::testing {

// The board in its own frame, drawn at k px/mm: inner corner (i, j) at board (i sq, j sq) mm,
// squares from -1 to nx (ny), a white margin of one square; returns the image and the map
// board mm -> that image's px.
inline cv::Mat board_texture(int nx, int ny, double sq, double k, cv::Matx33d& mm_to_tex) {
  const double margin = sq;
  const double x0 = -sq - margin, y0 = -sq - margin;
  const int w = static_cast<int>((nx + 1) * sq + 2 * margin) * static_cast<int>(k);
  const int h = static_cast<int>((ny + 1) * sq + 2 * margin) * static_cast<int>(k);
  cv::Mat t(h, w, CV_8UC1, cv::Scalar(225));
  for (int j = -1; j < ny; ++j)
    for (int i = -1; i < nx; ++i)
      if (((i + j) & 1) == 0)
        cv::rectangle(t, cv::Point2d((i * sq - x0) * k, (j * sq - y0) * k), cv::Point2d(((i + 1) * sq - x0) * k - 1, ((j + 1) * sq - y0) * k - 1),
                      cv::Scalar(25), cv::FILLED);
  // Pixel centres at integers: tex = k (mm - origin) - 0.5.
  mm_to_tex = cv::Matx33d(k, 0, -x0 * k - 0.5, 0, k, -y0 * k - 0.5, 0, 0, 1);
  cv::GaussianBlur(t, t, cv::Size(0, 0), 0.5 * k / 4.0 + 0.3);
  return t;
}

// A camera image of size `size` where board mm p appears at H p (homography), grey belt around it.
inline cv::Mat board_image(int nx, int ny, double sq, const cv::Matx33d& H, cv::Size size, double noise = 1.5) {
  cv::Matx33d T;
  const cv::Mat tex = board_texture(nx, ny, sq, 8.0, T);
  const cv::Matx33d M = H * T.inv();  // texture px -> image px
  cv::Mat out;
  cv::warpPerspective(tex, out, cv::Mat(M), size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(60));
  if (noise > 0) {
    cv::Mat n(size, CV_16S);
    cv::RNG rng(7);
    rng.fill(n, cv::RNG::NORMAL, 0, noise);
    cv::Mat s;
    out.convertTo(s, CV_16S);
    s += n;
    s.convertTo(out, CV_8U);
  }
  return out;
}

inline cv::Point2d apply(const cv::Matx33d& H, double x, double y) {
  const cv::Vec3d p = H * cv::Vec3d(x, y, 1.0);
  return {p[0] / p[2], p[1] / p[2]};
}

}  // namespace pickline::testing
