#pragma once
// Test-side scenes drawn with plain OpenCV calls (not pickline's renderer): backgrounds of several
// kinds and the five workpieces from hand formulas, with their true pixel centroids and angles.
// Used as an independent expectation for the detector.
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "pickline/camera/calibration.hpp"
#include "pickline/camera/image.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pickline::testing {

enum class Background { Uniform, Gradient, Blotchy, Light };

struct DrawnPiece {
  sim::WorkpieceKind kind;
  double u, v;      // centroid [px]
  double angle;     // belt-frame angle [rad] (belt y = image up)
};

// A scene at `mm_per_px`, belt frame = (u, -v) * mm_per_px (homography diag(s, s) and board pose 0).
struct DrawnScene {
  cv::Mat rgb;  // CV_8UC3, R G B order
  std::vector<DrawnPiece> pieces;
  double mm_per_px{0.2};

  camera::Calibration calibration() const {
    camera::Calibration c;
    c.image_width = rgb.cols;
    c.image_height = rgb.rows;
    c.homography = {mm_per_px, 0, 0, 0, mm_per_px, 0, 0, 0, 1};
    return c;
  }
  camera::Image image(bool color) const {
    if (color) return camera::copy_image({rgb.data, rgb.cols, rgb.rows, rgb.step[0], camera::PixelFormat::Rgb8});
    cv::Mat grey;
    cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
    return camera::copy_image({grey.data, grey.cols, grey.rows, grey.step[0], camera::PixelFormat::Mono8});
  }
};

inline cv::Scalar color_of(sim::WorkpieceKind k) {
  switch (k) {
    case sim::WorkpieceKind::WhiteRound: return {240, 240, 236};
    case sim::WorkpieceKind::GreenRound: return {30, 170, 60};
    case sim::WorkpieceKind::PcbCable: return {220, 150, 40};
    case sim::WorkpieceKind::RedSquare: return {215, 30, 30};
    case sim::WorkpieceKind::BlueTriangle: return {30, 60, 215};
  }
  return {128, 128, 128};
}

inline cv::Mat background(Background b, cv::Size size, std::uint64_t seed) {
  cv::Mat m(size, CV_8UC3);
  cv::RNG rng(seed);
  switch (b) {
    case Background::Uniform:
      m.setTo(cv::Scalar(45, 45, 48));
      break;
    case Background::Gradient:  // a left-right and top-bottom lighting gradient (x2.5 across)
      for (int v = 0; v < size.height; ++v)
        for (int u = 0; u < size.width; ++u) {
          const double g = 18 + 20.0 * u / size.width + 10.0 * v / size.height;
          m.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(g), cv::saturate_cast<uchar>(g * 1.05), cv::saturate_cast<uchar>(g));
        }
      break;
    case Background::Blotchy: {  // wood/fabric-like blotches: blurred noise, a different texture from the renderer's
      cv::Mat n(size, CV_32F);
      rng.fill(n, cv::RNG::NORMAL, 0.0, 1.0);
      cv::GaussianBlur(n, n, cv::Size(0, 0), 6.0);
      cv::normalize(n, n, -1, 1, cv::NORM_MINMAX);
      for (int v = 0; v < size.height; ++v)
        for (int u = 0; u < size.width; ++u) {
          const double g = 35 + 10 * n.at<float>(v, u);
          m.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(g * 1.1), cv::saturate_cast<uchar>(g), cv::saturate_cast<uchar>(g * 0.85));
        }
      break;
    }
    case Background::Light:
      m.setTo(cv::Scalar(175, 178, 180));
      break;
  }
  return m;
}

// Draws a piece whose centroid is at (u, v) px with belt-frame angle `angle`, sizes from Table 3,
// with exact area coverage: 8 x 8 point samples per pixel tested against the shape (half-planes of
// the polygon's edges, or the disc), the covered fraction blended (cv::LINE_AA drawing would make
// shapes about half a pixel fat, and cv::fillConvexPoly is biased by half a pixel).
inline void draw_piece(cv::Mat& img, const DrawnPiece& p, double mm_per_px) {
  constexpr int sup = 8;
  const cv::Scalar col = color_of(p.kind);
  const double s = 1.0 / mm_per_px;
  const double reach = 52.0 * s + 2;
  cv::Rect roi(static_cast<int>(p.u - reach), static_cast<int>(p.v - reach), static_cast<int>(2 * reach) + 1,
               static_cast<int>(2 * reach) + 1);
  roi &= cv::Rect(0, 0, img.cols, img.rows);
  // inside(u, v) in image pixel coordinates.
  std::vector<cv::Point2d> vertices;
  double disc = 0.0;
  // Local (x, y) [mm] turned by the belt angle; belt y up = image v down.
  auto poly = [&](std::vector<std::pair<double, double>> local_mm) {
    for (auto [x, y] : local_mm) {
      const double bx = x * std::cos(p.angle) - y * std::sin(p.angle);
      const double by = x * std::sin(p.angle) + y * std::cos(p.angle);
      vertices.emplace_back(p.u + bx * s, p.v - by * s);
    }
  };
  switch (p.kind) {
    case sim::WorkpieceKind::WhiteRound:
    case sim::WorkpieceKind::GreenRound: {
      const double r = (p.kind == sim::WorkpieceKind::WhiteRound ? 35.0 : 10.0) * s;
      disc = r;
      break;
    }
    case sim::WorkpieceKind::PcbCable:
      poly({{-50, -6}, {50, -6}, {50, 6}, {-50, 6}});
      break;
    case sim::WorkpieceKind::RedSquare:
      poly({{-10, -10}, {10, -10}, {10, 10}, {-10, 10}});
      break;
    case sim::WorkpieceKind::BlueTriangle: {
      const double r = 35.0 / std::sqrt(3.0);
      poly({{r, 0}, {r * std::cos(2 * std::numbers::pi / 3), r * std::sin(2 * std::numbers::pi / 3)},
            {r * std::cos(4 * std::numbers::pi / 3), r * std::sin(4 * std::numbers::pi / 3)}});
      break;
    }
  }
  // Image vertices run clockwise on screen when counter-clockwise on the belt (v points down).
  auto inside = [&](double u, double v) {
    if (disc > 0) return (u - p.u) * (u - p.u) + (v - p.v) * (v - p.v) <= disc * disc;
    double sign = 0;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const auto& a = vertices[i];
      const auto& b = vertices[(i + 1) % vertices.size()];
      const double cr = (b.x - a.x) * (v - a.y) - (b.y - a.y) * (u - a.x);
      if (sign == 0) sign = cr;
      if (cr * sign < 0) return false;
    }
    return true;
  };
  cv::Mat part = img(roi);
  for (int r = 0; r < roi.height; ++r)
    for (int c = 0; c < roi.width; ++c) {
      const double u0 = roi.x + c, v0 = roi.y + r;
      // Far from the edge: fully in or out without sampling (signed distance to the boundary).
      double dist;
      if (disc > 0) {
        dist = disc - std::hypot(u0 - p.u, v0 - p.v);
      } else {
        dist = 1e300;
        for (std::size_t i = 0; i < vertices.size(); ++i) {
          const auto& a = vertices[i];
          const auto& b = vertices[(i + 1) % vertices.size()];
          const double len = std::hypot(b.x - a.x, b.y - a.y);
          double d = ((b.x - a.x) * (v0 - a.y) - (b.y - a.y) * (u0 - a.x)) / len;
          dist = std::min(dist, d);
        }
        // The winding decides the sign: make "inside" positive.
        double area2 = 0;
        for (std::size_t i = 0; i < vertices.size(); ++i) {
          const auto& a = vertices[i];
          const auto& b = vertices[(i + 1) % vertices.size()];
          area2 += a.x * b.y - a.y * b.x;
        }
        if (area2 < 0) {
          dist = 1e300;
          for (std::size_t i = 0; i < vertices.size(); ++i) {
            const auto& a = vertices[i];
            const auto& b = vertices[(i + 1) % vertices.size()];
            const double len = std::hypot(b.x - a.x, b.y - a.y);
            dist = std::min(dist, -((b.x - a.x) * (v0 - a.y) - (b.y - a.y) * (u0 - a.x)) / len);
          }
        }
      }
      if (dist < -0.75) continue;
      int hits = sup * sup;
      if (dist <= 0.75) {
        hits = 0;
        for (int i = 0; i < sup; ++i)
          for (int j = 0; j < sup; ++j) hits += inside(u0 - 0.5 + (i + 0.5) / sup, v0 - 0.5 + (j + 0.5) / sup) ? 1 : 0;
      }
      const double w = static_cast<double>(hits) / (sup * sup);
      if (w <= 0) continue;
      auto& px = part.at<cv::Vec3b>(r, c);
      for (int k = 0; k < 3; ++k) px[k] = cv::saturate_cast<std::uint8_t>(px[k] * (1 - w) + col[k] * w);
    }
}

// Adds Gaussian noise and a slight optical blur.
inline void degrade(cv::Mat& img, double blur_sigma, double noise_sigma, std::uint64_t seed) {
  if (blur_sigma > 0) cv::GaussianBlur(img, img, cv::Size(0, 0), blur_sigma);
  if (noise_sigma > 0) {
    cv::Mat n(img.size(), CV_16SC3);
    cv::RNG rng(seed);
    rng.fill(n, cv::RNG::NORMAL, 0.0, noise_sigma);
    cv::Mat f;
    img.convertTo(f, CV_16SC3);
    f += n;
    f.convertTo(img, CV_8UC3);
  }
}

}  // namespace pickline::testing
