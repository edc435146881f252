// Detector step 3: each blob measured at full resolution. The edge is where the residual is half
// the blob's own contrast (for any symmetric blur, optics or motion, that is the true edge), the
// centroid and second moments use a soft membership across the edge band (sub-pixel), the outline
// and its enclosing shapes give the shape features, the interior gives the mean colour.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "detector_internal.hpp"

namespace pickline::vision::detail {


BlobMeasure measure_blob(const cv::Mat& full, const std::vector<cv::Point>& blob_work, double scale,
                         const BackgroundModel& model, const Segmentation& seg, const DetectorConfig& config) {
  BlobMeasure m;
  const int ch = full.channels();
  const cv::Rect bw = cv::boundingRect(blob_work);
  const int margin = static_cast<int>(std::ceil(3 * scale)) + 2;
  cv::Rect roi(static_cast<int>(std::floor(bw.x * scale)) - margin, static_cast<int>(std::floor(bw.y * scale)) - margin,
               static_cast<int>(std::ceil(bw.width * scale)) + 2 * margin,
               static_cast<int>(std::ceil(bw.height * scale)) + 2 * margin);
  roi &= cv::Rect(0, 0, full.cols, full.rows);
  if (roi.width < 3 || roi.height < 3) return m;

  // Support: the working-resolution blob scaled up and dilated (keeps neighbours out).
  cv::Mat support = cv::Mat::zeros(roi.size(), CV_8U);
  {
    std::vector<cv::Point> pts;
    pts.reserve(blob_work.size());
    const double off = 0.5 * (scale - 1.0);
    for (const auto& p : blob_work)
      pts.emplace_back(static_cast<int>(std::lround(p.x * scale + off)) - roi.x,
                       static_cast<int>(std::lround(p.y * scale + off)) - roi.y);
    cv::fillPoly(support, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(255));
    const int k = 2 * static_cast<int>(std::ceil(2 * scale)) + 1;
    cv::dilate(support, support, cv::getStructuringElement(cv::MORPH_RECT, {k, k}));
  }

  // Residual at full resolution against the same background model, in 8 bits (the model rounded to
  // the nearest grey level: at most half a level off, symmetric, far below any edge contrast).
  cv::Mat bg8, diff, R;
  model.render_full(roi, scale).convertTo(bg8, CV_8U);
  cv::absdiff(full(roi), bg8, diff);
  if (ch == 3) {
    std::vector<cv::Mat> c3;
    cv::split(diff, c3);
    cv::max(c3[0], c3[1], R);
    cv::max(R, c3[2], R);
  } else {
    R = diff;
  }

  // Contrast: median residual over the supported pixels above the detection threshold (every
  // third row and column: a median needs no more), from a histogram.
  std::array<int, 256> hist{};
  int count = 0;
  const int above = static_cast<int>(std::floor(seg.threshold));
  for (int r = 0; r < roi.height; r += 3) {
    const auto* sp = support.ptr<std::uint8_t>(r);
    const auto* p = R.ptr<std::uint8_t>(r);
    for (int c = 0; c < roi.width; c += 3)
      if (sp[c] && p[c] > above) ++hist[p[c]], ++count;
  }
  if (count < 4) return m;
  int acc = 0, level = 0;
  for (; level < 256; ++level) {
    acc += hist[static_cast<std::size_t>(level)];
    if (2 * acc >= count) break;
  }
  const double contrast = level;
  m.contrast = contrast;

  cv::Mat bin;
  cv::threshold(R, bin, 0.5 * contrast, 255, cv::THRESH_BINARY);
  bin &= support;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(bin, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return m;
  std::size_t best = 0;
  double best_area = -1.0;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    const double a = cv::contourArea(contours[i]);
    if (a > best_area) best_area = a, best = i;
  }
  const auto& outline = contours[best];
  cv::Mat filled = cv::Mat::zeros(roi.size(), CV_8U);
  cv::drawContours(filled, contours, static_cast<int>(best), cv::Scalar(255), cv::FILLED);

  const cv::Rect ob = cv::boundingRect(outline);
  const int e = config.edge_margin;
  m.partial = roi.x + ob.x <= e || roi.y + ob.y <= e || roi.x + ob.x + ob.width >= full.cols - e ||
              roi.y + ob.y + ob.height >= full.rows - e;

  // Soft membership: 1 inside, a ramp from 1/4 to 3/4 of the contrast across the edge band (so
  // that membership(c/2 + d) + membership(c/2 - d) = 1: a blurred edge is split at its middle).
  // Interior moments from the binary mask, the band pixel by pixel.
  cv::Mat interior, band;
  const int grow = std::max(2, static_cast<int>(std::ceil(scale)) + 1);
  const auto kg = cv::getStructuringElement(cv::MORPH_RECT, {2 * grow + 1, 2 * grow + 1});
  cv::erode(filled, interior, kg);
  cv::dilate(filled, band, kg);
  band &= support;
  // Weights: the ramp on the band, 1 on the interior, 0 elsewhere; one moments() call.
  cv::Mat W;
  R.convertTo(W, CV_32F, 1.0 / (0.5 * contrast), -0.5);  // (R - c/4) / (c/2)
  cv::threshold(W, W, 1.0, 1.0, cv::THRESH_TRUNC);
  cv::threshold(W, W, 0.0, 0.0, cv::THRESH_TOZERO);
  W.setTo(0.0f, band == 0);
  W.setTo(1.0f, interior);
  const cv::Moments mw = cv::moments(W, false);
  const double m00 = mw.m00, m10 = mw.m10, m01 = mw.m01, m20 = mw.m20, m11 = mw.m11, m02 = mw.m02;
  const cv::Moments mi = cv::moments(interior, true);
  if (m00 <= 0.0) return m;
  m.area = m00;
  const double cx = m10 / m00, cy = m01 / m00;  // ROI coordinates
  m.mu20 = m20 / m00 - cx * cx;
  m.mu11 = m11 / m00 - cx * cy;
  m.mu02 = m02 / m00 - cy * cy;
  m.cu = cx + roi.x;
  m.cv = cy + roi.y;
  std::array<double, 3> color{};
  if (mi.m00 > 0) {
    const cv::Scalar mean = cv::mean(full(roi), interior);
    for (int k = 0; k < ch; ++k) color[static_cast<std::size_t>(k)] = mean[k];
  } else {
    color[0] = model.at(0, m.cu / scale, m.cv / scale) + contrast;
  }
  if (ch == 1) color[1] = color[2] = color[0];
  m.color = color;
  for (int k = 0; k < 3; ++k)
    m.background[static_cast<std::size_t>(k)] =
        model.at(ch == 3 ? k : 0, (m.cu + 0.5) / scale - 0.5, (m.cv + 0.5) / scale - 0.5);

  m.contour.reserve(outline.size());
  for (const auto& p : outline) m.contour.emplace_back(static_cast<float>(p.x + roi.x), static_cast<float>(p.y + roi.y));
  cv::approxPolyDP(m.contour, m.polygon, 1.5, true);

  const cv::RotatedRect rr = cv::minAreaRect(m.contour);  // (rotating calipers on the hull inside)
  m.rect_long = std::max(rr.size.width, rr.size.height);
  m.rect_short = std::min(rr.size.width, rr.size.height);
  // The outline runs through pixel centres on the 50 % edge: the true edge lies half a pixel
  // further out, so enclosing shapes of the outline are grown by 0.5 px before the fill ratios.
  const double rl = m.rect_long + 1.0, rs = m.rect_short + 1.0;
  m.rect_fill = rl * rs > 0 ? m.area / (rl * rs) : 0.0;
  std::vector<cv::Point2f> hull, tri;
  cv::convexHull(m.contour, hull);
  cv::Point2f centre;
  float radius = 0.0f;
  cv::minEnclosingCircle(hull, centre, radius);
  const double rad = radius + 0.5;
  m.circle_fill = m.area / (std::numbers::pi * rad * rad);
  if (hull.size() >= 3) {
    // The hull simplified to 0.5 px first: minEnclosingTriangle is linear in its points but costly.
    std::vector<cv::Point2f> few;
    cv::approxPolyDP(hull, few, 0.5, true);
    if (few.size() < 3) few = hull;
    const double tri_area = cv::minEnclosingTriangle(few, tri);
    // grow the triangle's area by its perimeter x 0.5 px (same half-pixel as above)
    double perimeter = 0.0;
    for (std::size_t i = 0; i < tri.size(); ++i) {
      const auto d = tri[(i + 1) % tri.size()] - tri[i];
      perimeter += std::hypot(d.x, d.y);
    }
    const double grown = tri_area + 0.5 * perimeter;
    m.triangle_fill = grown > 0 ? m.area / grown : 0.0;
  }
  m.valid = true;
  return m;
}

}  // namespace pickline::vision::detail
