// The five kinds as outlines in the belt frame (Table 3 sizes), their areas, and angle reduction
// modulo a kind's symmetry. The local frames are defined in workpiece_geometry.hpp.
#include "pickline/camera/workpiece_geometry.hpp"

#include <cmath>
#include <numbers>

#include "pickline/camera/detection.hpp"

namespace pickline::camera {

std::string_view kind_name(std::optional<sim::WorkpieceKind> kind) noexcept {
  return kind ? sim::shape_of(*kind).name : std::string_view("unknown");
}

std::optional<std::optional<sim::WorkpieceKind>> kind_from_name(std::string_view name) noexcept {
  if (name == "unknown") return std::optional<sim::WorkpieceKind>{};
  if (auto k = sim::workpiece_kind_from_string(name)) return std::optional<sim::WorkpieceKind>{*k};
  return std::nullopt;
}

bool is_round(sim::WorkpieceKind kind) noexcept {
  return kind == sim::WorkpieceKind::WhiteRound || kind == sim::WorkpieceKind::GreenRound;
}

double workpiece_area(sim::WorkpieceKind kind) noexcept {
  const auto& s = sim::shape_of(kind);
  switch (kind) {
    case sim::WorkpieceKind::WhiteRound:
    case sim::WorkpieceKind::GreenRound:
      return std::numbers::pi * 0.25 * s.length * s.length;
    case sim::WorkpieceKind::PcbCable:
    case sim::WorkpieceKind::RedSquare:
      return s.length * s.width;
    case sim::WorkpieceKind::BlueTriangle:
      return std::sqrt(3.0) / 4.0 * s.length * s.length;
  }
  return 0.0;
}

std::vector<BeltPoint> workpiece_outline(sim::WorkpieceKind kind, BeltPoint centre, double angle,
                                         int circle_segments) {
  const auto& s = sim::shape_of(kind);
  std::vector<std::array<double, 2>> local;
  switch (kind) {
    case sim::WorkpieceKind::WhiteRound:
    case sim::WorkpieceKind::GreenRound: {
      const int n = circle_segments < 8 ? 8 : circle_segments;
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * i / n;
        local.push_back({0.5 * s.length * std::cos(a), 0.5 * s.length * std::sin(a)});
      }
      break;
    }
    case sim::WorkpieceKind::PcbCable:
    case sim::WorkpieceKind::RedSquare: {
      const double hx = 0.5 * s.length, hy = 0.5 * s.width;
      local = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
      break;
    }
    case sim::WorkpieceKind::BlueTriangle: {
      const double r = s.length / std::sqrt(3.0);  // circumradius
      for (int i = 0; i < 3; ++i) {
        const double a = 2.0 * std::numbers::pi * i / 3.0;
        local.push_back({r * std::cos(a), r * std::sin(a)});
      }
      break;
    }
  }
  const double c = std::cos(angle), sn = std::sin(angle);
  std::vector<BeltPoint> out;
  out.reserve(local.size());
  for (const auto& p : local) out.push_back({centre.x + c * p[0] - sn * p[1], centre.y + sn * p[0] + c * p[1]});
  return out;
}

double reduce_angle(double angle, double symmetry) noexcept {
  if (!(symmetry > 0.0)) return 0.0;
  double a = std::fmod(angle + 0.5 * symmetry, symmetry);
  if (a < 0.0) a += symmetry;
  return a - 0.5 * symmetry;
}

double angle_distance(double a, double b, double symmetry) noexcept {
  if (!(symmetry > 0.0)) return 0.0;
  return std::abs(reduce_angle(a - b, symmetry));
}

std::string_view to_string(Shape shape) noexcept {
  switch (shape) {
    case Shape::Round:
      return "round";
    case Shape::Rectangle:
      return "rectangle";
    case Shape::Square:
      return "square";
    case Shape::Triangle:
      return "triangle";
    case Shape::Other:
      return "other";
  }
  return "other";
}

double shape_symmetry(Shape shape) noexcept {
  switch (shape) {
    case Shape::Round:
      return 0.0;
    case Shape::Rectangle:
      return std::numbers::pi;
    case Shape::Square:
      return 0.5 * std::numbers::pi;
    case Shape::Triangle:
      return 2.0 * std::numbers::pi / 3.0;
    case Shape::Other:
      return 2.0 * std::numbers::pi;
  }
  return 2.0 * std::numbers::pi;
}

}  // namespace pickline::camera
