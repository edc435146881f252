#include "WorkpieceOutline.h"

#include <cmath>
#include <numbers>

namespace pickline::widgets {

std::vector<pick::Point2> workpieceOutline(sim::WorkpieceKind kind, int circleSides) {
  const auto& shape = sim::shape_of(kind);
  std::vector<pick::Point2> out;
  switch (kind) {
    case sim::WorkpieceKind::WhiteRound:
    case sim::WorkpieceKind::GreenRound: {
      const int n = std::max(8, circleSides);
      const double r = 0.5 * shape.length;
      for (int i = 0; i < n; ++i) {
        const double a = 2.0 * std::numbers::pi * i / n;
        out.push_back({r * std::cos(a), r * std::sin(a)});
      }
      break;
    }
    case sim::WorkpieceKind::PcbCable:
    case sim::WorkpieceKind::RedSquare: {
      const double hx = 0.5 * shape.length, hy = 0.5 * shape.width;
      out = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
      break;
    }
    case sim::WorkpieceKind::BlueTriangle: {
      // Equilateral, side s, centroid at the origin: circumradius s / sqrt(3).
      const double r = shape.length / std::sqrt(3.0);
      for (int i = 0; i < 3; ++i) {
        const double a = std::numbers::pi / 2.0 + 2.0 * std::numbers::pi * i / 3.0;
        out.push_back({r * std::cos(a), r * std::sin(a)});
      }
      break;
    }
  }
  return out;
}

double workpieceThickness(sim::WorkpieceKind kind) { return kind == sim::WorkpieceKind::PcbCable ? 2.0 : 3.0; }

Rgb workpieceColor(sim::WorkpieceKind kind) {
  switch (kind) {
    case sim::WorkpieceKind::WhiteRound:
      return {0xf4, 0xf4, 0xf0};
    case sim::WorkpieceKind::GreenRound:
      return {0x3c, 0xb0, 0x4a};
    case sim::WorkpieceKind::PcbCable:
      return {0xd9, 0x8c, 0x1f};
    case sim::WorkpieceKind::RedSquare:
      return {0xd6, 0x2d, 0x2d};
    case sim::WorkpieceKind::BlueTriangle:
      return {0x2f, 0x5f, 0xd0};
  }
  return {128, 128, 128};
}

}  // namespace pickline::widgets
