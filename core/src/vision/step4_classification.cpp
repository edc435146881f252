// Detector step 4: shape class from scale-free features of the outline, then the kind as the best
// product of shape score, size score (with a calibration: ln(area / Table 3 area)) and colour
// score (colour frames: hue and saturation of the blob's mean colour); unknown when the best
// score is low or a second kind scores nearly as well. Angles follow the kinds' local frames
// (pickline/camera/workpiece_geometry.hpp), in the image frame and, through the calibration's
// local Jacobian, in the belt frame.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "detector_internal.hpp"
#include "pickline/camera/workpiece_geometry.hpp"

namespace pickline::vision::detail {

namespace {

using sim::WorkpieceKind;
using camera::reduce_angle;
using camera::Shape;
constexpr double kPi = std::numbers::pi;

double bell(double x, double mu, double sigma) {
  const double z = (x - mu) / sigma;
  return std::exp(-0.5 * z * z);
}

struct Hsv {
  double h{0.0};  // [deg]
  double s{0.0};  // [0, 1]
  double v{0.0};  // [DN]
};

Hsv to_hsv(const std::array<double, 3>& rgb) {
  const double r = rgb[0], g = rgb[1], b = rgb[2];
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  Hsv o;
  o.v = mx;
  o.s = mx > 0 ? (mx - mn) / mx : 0.0;
  if (mx - mn < 1e-9) return o;
  if (mx == r) o.h = 60.0 * std::fmod((g - b) / (mx - mn) + 6.0, 6.0);
  else if (mx == g) o.h = 60.0 * ((b - r) / (mx - mn) + 2.0);
  else o.h = 60.0 * ((r - g) / (mx - mn) + 4.0);
  return o;
}

double hue_distance(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return std::min(d, 360.0 - d);
}

// Colour score of a kind: the paper names the colours (white, green, red, blue); the soft PCB cable
// is amber polyimide.
double color_score(WorkpieceKind kind, const BlobMeasure& m) {
  const Hsv o = to_hsv(m.color);
  const double brighter = std::max({m.background[0], m.background[1], m.background[2]});
  auto chromatic = [&](double hue) {
    return bell(hue_distance(o.h, hue), 0.0, 18.0) * bell(std::max(0.0, 0.35 - o.s), 0.0, 0.10);
  };
  switch (kind) {
    case WorkpieceKind::WhiteRound:
      return bell(std::max(0.0, o.s - 0.12), 0.0, 0.08) * (o.v > brighter ? 1.0 : 0.2);
    case WorkpieceKind::GreenRound:
      return chromatic(135.0);
    case WorkpieceKind::PcbCable:
      return chromatic(35.0);
    case WorkpieceKind::RedSquare:
      return chromatic(0.0);
    case WorkpieceKind::BlueTriangle:
      return chromatic(228.0);
  }
  return 0.0;
}

Shape shape_of_kind(WorkpieceKind kind) {
  switch (kind) {
    case WorkpieceKind::WhiteRound:
    case WorkpieceKind::GreenRound:
      return Shape::Round;
    case WorkpieceKind::PcbCable:
      return Shape::Rectangle;
    case WorkpieceKind::RedSquare:
      return Shape::Square;
    case WorkpieceKind::BlueTriangle:
      return Shape::Triangle;
  }
  return Shape::Other;
}

struct ShapeScores {
  double round{0}, rectangle{0}, cable{0}, square{0}, triangle{0};
};

ShapeScores shape_scores(const BlobMeasure& m) {
  ShapeScores s;
  const double aspect = m.rect_short > 0 ? (m.rect_long + 1.0) / (m.rect_short + 1.0) : 1e9;
  const double la = std::log(aspect);
  s.round = bell(m.circle_fill, 1.0, 0.06) * bell(la, 0.0, 0.10);
  s.square = bell(m.rect_fill, 1.0, 0.06) * bell(la, 0.0, 0.10) * bell(m.circle_fill, 2.0 / kPi, 0.08);
  s.triangle = bell(m.triangle_fill, 1.0, 0.06) * bell(m.rect_fill, 0.5, 0.07);
  s.cable = bell(m.rect_fill, 1.0, 0.06) * bell(la, std::log(100.0 / 12.0), 0.20);
  // Any elongated rectangle (aspect above 2.5) for the shape class.
  s.rectangle = bell(m.rect_fill, 1.0, 0.06) * (aspect > 2.5 ? 1.0 : bell(aspect, 2.5, 0.3));
  return s;
}

double shape_score(const ShapeScores& s, WorkpieceKind kind) {
  switch (kind) {
    case WorkpieceKind::WhiteRound:
    case WorkpieceKind::GreenRound:
      return s.round;
    case WorkpieceKind::PcbCable:
      return s.cable;
    case WorkpieceKind::RedSquare:
      return s.square;
    case WorkpieceKind::BlueTriangle:
      return s.triangle;
  }
  return 0.0;
}

using Jacobian = std::array<double, 4>;

cv::Point2d apply(const Jacobian& J, cv::Point2d d) { return {J[0] * d.x + J[1] * d.y, J[2] * d.x + J[3] * d.y}; }

// Angle of the shape's local frame, measured with directions mapped through J.
double shape_angle(Shape shape, const BlobMeasure& m, const Jacobian& J) {
  switch (shape) {
    case Shape::Round:
    case Shape::Other:
      return 0.0;
    case Shape::Rectangle: {
      const double t = 0.5 * std::atan2(2.0 * m.mu11, m.mu20 - m.mu02);
      const cv::Point2d d = apply(J, {std::cos(t), std::sin(t)});
      return reduce_angle(std::atan2(d.y, d.x), kPi);
    }
    case Shape::Square:
    case Shape::Triangle: {
      const auto& p = m.polygon;
      if (p.size() < 3) return 0.0;
      std::vector<cv::Point2d> q;
      for (const auto& v : p) q.push_back(apply(J, {v.x, v.y}));
      double area2 = 0.0;
      for (std::size_t i = 0; i < q.size(); ++i) {
        const auto& a = q[i];
        const auto& b = q[(i + 1) % q.size()];
        area2 += a.x * b.y - a.y * b.x;
      }
      const double n = shape == Shape::Square ? 4.0 : 3.0;
      double c = 0.0, s = 0.0;
      for (std::size_t i = 0; i < q.size(); ++i) {
        cv::Point2d e = q[(i + 1) % q.size()] - q[i];
        if (area2 < 0) e = -e;  // counter-clockwise edges
        const double w = e.x * e.x + e.y * e.y;
        const double phi = std::atan2(e.y, e.x);
        c += w * std::cos(n * phi), s += w * std::sin(n * phi);
      }
      const double phi = std::atan2(s, c) / n;
      // Square: edges run along the local axes. Triangle: counter-clockwise edges point at
      // angle + 150 deg (+ k 120 deg) for a vertex on local +x.
      return shape == Shape::Square ? reduce_angle(phi, 0.5 * kPi) : reduce_angle(phi - 150.0 * kPi / 180.0, 2.0 * kPi / 3.0);
    }
  }
  return 0.0;
}

}  // namespace

using camera::reduce_angle;
using camera::Shape;

void classify(const BlobMeasure& m, bool color, const std::optional<camera::PixelMapping>& mapping,
              const DetectorConfig& config, camera::Detection& out) {
  out.partial = m.partial;
  out.centroid_px = {m.cu, m.cv};
  out.area_px = m.area;
  out.length_px = m.rect_long + 1.0;
  out.width_px = m.rect_short + 1.0;
  out.contour.clear();
  std::vector<cv::Point2f> simple;
  cv::approxPolyDP(m.contour, simple, 1.0, true);
  for (const auto& p : simple) out.contour.push_back({p.x, p.y});

  Jacobian J{1.0, 0.0, 0.0, 1.0};
  double det = 1.0;
  if (mapping) {
    if (const auto b = mapping->to_belt({m.cu, m.cv})) {
      J = mapping->belt_jacobian({m.cu, m.cv});
      det = std::abs(J[0] * J[3] - J[1] * J[2]);
      out.calibrated = det > 0.0;
      out.position = *b;
      out.area_mm2 = m.area * det;
      out.length_mm = out.length_px * std::sqrt(det);
      out.width_mm = out.width_px * std::sqrt(det);
    }
  }

  const ShapeScores ss = shape_scores(m);
  struct Cand {
    WorkpieceKind kind;
    double score;
  };
  std::vector<Cand> cands;
  for (const auto& shape : sim::workpiece_shapes()) {
    const WorkpieceKind k = shape.kind;
    double score = m.partial ? 1.0 : shape_score(ss, k);
    if (out.calibrated) {
      const double ratio = out.area_mm2 / camera::workpiece_area(k);
      score *= m.partial ? (ratio <= 1.3 ? 1.0 : bell(std::log(ratio / 1.3), 0.0, config.size_sigma))
                         : bell(std::log(ratio), 0.0, config.size_sigma);
    }
    if (color) score *= color_score(k, m);
    cands.push_back({k, score});
  }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) { return a.score > b.score; });
  const bool informative = !m.partial || color;  // a cut piece in a mono frame says nothing
  const bool accepted = informative && cands[0].score >= config.min_confidence &&
                        cands[1].score < config.ambiguity_ratio * cands[0].score;
  out.kind = accepted ? std::optional<WorkpieceKind>(cands[0].kind) : std::nullopt;
  out.confidence = std::clamp(m.partial ? 0.5 * cands[0].score : cands[0].score, 0.0, 1.0);
  if (!informative) out.confidence = 0.0;

  // Shape class: the kind's shape when a kind was accepted, else the best generic shape.
  if (m.partial) {
    out.shape = Shape::Other;
  } else if (out.kind) {
    out.shape = shape_of_kind(*out.kind);
  } else {
    const std::array<std::pair<Shape, double>, 4> s{
        {{Shape::Round, ss.round}, {Shape::Rectangle, ss.rectangle}, {Shape::Square, ss.square}, {Shape::Triangle, ss.triangle}}};
    const auto best = std::max_element(s.begin(), s.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    out.shape = best->second >= 0.3 ? best->first : Shape::Other;
  }
  const double sym = out.kind ? sim::shape_of(*out.kind).symmetry : camera::shape_symmetry(out.shape);
  out.angle_px = reduce_angle(shape_angle(out.shape, m, {1.0, 0.0, 0.0, 1.0}), sym);
  out.angle = out.calibrated ? reduce_angle(shape_angle(out.shape, m, J), sym) : 0.0;
  if (out.shape == Shape::Other) out.angle_px = out.angle = 0.0;
}

}  // namespace pickline::vision::detail
