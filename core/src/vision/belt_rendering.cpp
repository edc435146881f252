// Rendering of belt-camera frames (renderer.hpp). The order follows the physics of one exposure:
// 1. the belt texture, shifted by the belt travel (the belt and everything on it move together);
// 2. the workpieces drawn anti-aliased at their mid-exposure positions;
// 3. motion blur: a box of length speed * exposure along the direction of travel (exact for a
//    scene that moves rigidly during the exposure);
// 4. fixed lighting (vignetting + gradient) and gain, then sensor noise, quantised to the format.
#include <opencv2/imgproc.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <numbers>
#include <mutex>
#include <random>

#include "opencv_image.hpp"
#include "pickline/camera/workpiece_geometry.hpp"
#include "pickline/vision/renderer.hpp"

namespace pickline::vision {

namespace {

constexpr int kNoisePad = 65537;  // noise table slack: frames start at different offsets

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ULL + b * 0xD1B54A32D192ED03ULL + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double luminance(const std::array<std::uint8_t, 3>& rgb) {
  return 0.299 * rgb[0] + 0.587 * rgb[1] + 0.114 * rgb[2];
}

}  // namespace

std::array<std::uint8_t, 3> rendered_color(sim::WorkpieceKind kind) noexcept {
  switch (kind) {
    case sim::WorkpieceKind::WhiteRound:
      return {232, 232, 226};
    case sim::WorkpieceKind::GreenRound:
      return {46, 160, 72};
    case sim::WorkpieceKind::PcbCable:
      return {212, 146, 54};
    case sim::WorkpieceKind::RedSquare:
      return {205, 38, 38};
    case sim::WorkpieceKind::BlueTriangle:
      return {38, 72, 205};
  }
  return {128, 128, 128};
}

Validation RenderConfig::validate() const {
  if (auto v = camera.validate(); !v.ok()) return with_prefix("camera.", v);
  if (auto v = check_range("noise_sigma", noise_sigma, 0.0, 50.0, "DN"); !v.ok()) return v;
  if (auto v = check_range("vignetting", vignetting, 0.0, 0.9, "(-)"); !v.ok()) return v;
  if (auto v = check_range("gradient", gradient, -0.9, 0.9, "(-)"); !v.ok()) return v;
  if (auto v = check_range("belt_brightness", belt_brightness, 0.0, 255.0, "DN"); !v.ok()) return v;
  if (auto v = check_range("belt_texture", belt_texture, 0.0, 100.0, "DN"); !v.ok()) return v;
  return check_range_open_low("gain", gain, 0.0, 10.0, "(-)");
}

struct BeltRenderer::Private {
  RenderConfig config;
  Validation error;
  int channels{1};
  int texture_width{0};
  cv::Mat texture;                // belt texture, height x texture_width, CV_8UC1 or CV_8UC3 (RGB)
  std::vector<std::uint16_t> gain;  // lighting x gain per pixel, Q8
  std::vector<std::int8_t> noise;   // N(0, sigma) samples
  // The last checkerboard composed over the belt (it lies still: only the noise changes per frame).
  std::mutex board_mutex;
  cv::Mat board_work;
  camera::CheckerboardPattern board_pattern;
  camera::BoardPose board_pose;
  double board_margin{-1.0};

  void build();
  cv::Mat base(double belt_travel) const;
  void draw_piece(cv::Mat& img, const camera::ScenePiece& p) const;
  void finish(const cv::Mat& work, std::uint64_t frame_index, camera::MutableImageView out) const;
  cv::Scalar color(std::array<std::uint8_t, 3> rgb, double scale) const {
    if (channels == 1) return cv::Scalar(std::clamp(luminance(rgb) * scale, 0.0, 255.0));
    return cv::Scalar(std::clamp(rgb[0] * scale, 0.0, 255.0), std::clamp(rgb[1] * scale, 0.0, 255.0),
                      std::clamp(rgb[2] * scale, 0.0, 255.0));
  }
};

void BeltRenderer::Private::build() {
  const auto& cam = config.camera;
  channels = config.format == camera::PixelFormat::Rgb8 ? 3 : 1;
  texture_width = 4096;
  while (texture_width < cam.width) texture_width *= 2;
  std::mt19937_64 rng(mix(config.seed, 1));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);

  // Texture: low-frequency blotches (separable cosine products, periodic along u), a weave with an
  // 8 px period, and a fixed per-pixel grain. Periodic in u with period texture_width.
  const int H = cam.height, T = texture_width;
  cv::Mat lum(H, T, CV_32F, cv::Scalar(config.belt_brightness));
  constexpr int kWaves = 14;
  std::vector<float> cu(static_cast<std::size_t>(T)), cv_(static_cast<std::size_t>(H));
  for (int k = 0; k < kWaves; ++k) {
    const int n = 2 + static_cast<int>(uni(rng) * 60.0);     // cycles over the texture width
    const double m = 0.3 + uni(rng) * 10.0;                   // cycles over the image height
    const double pu = uni(rng) * 2 * std::numbers::pi, pv = uni(rng) * 2 * std::numbers::pi;
    const double a = config.belt_texture * 0.55 * normal(rng) / std::sqrt(kWaves / 2.0);
    for (int u = 0; u < T; ++u) cu[u] = static_cast<float>(a * std::cos(2 * std::numbers::pi * n * u / T + pu));
    for (int v = 0; v < H; ++v) cv_[v] = static_cast<float>(std::cos(2 * std::numbers::pi * m * v / H + pv));
    for (int v = 0; v < H; ++v) {
      float* row = lum.ptr<float>(v);
      const float f = cv_[v];
      for (int u = 0; u < T; ++u) row[u] += f * cu[u];
    }
  }
  for (int v = 0; v < H; ++v) {
    float* row = lum.ptr<float>(v);
    const double wv = std::cos(2 * std::numbers::pi * v / 8.0);
    for (int u = 0; u < T; ++u)
      row[u] += static_cast<float>(0.25 * config.belt_texture * wv * std::cos(2 * std::numbers::pi * u / 8.0) +
                                   0.35 * config.belt_texture * normal(rng));
  }
  if (channels == 1) {
    lum.convertTo(texture, CV_8U);
  } else {
    cv::Mat r, g, b;
    lum.convertTo(r, CV_8U, 0.97);
    lum.convertTo(g, CV_8U, 1.00);
    lum.convertTo(b, CV_8U, 1.06);
    cv::merge(std::vector<cv::Mat>{r, g, b}, texture);
  }

  // Lighting: radial vignetting (quadratic in the distance from the centre, `vignetting` lost at
  // the corners) times a linear gradient from left to right, times the gain; Q8.
  gain.resize(static_cast<std::size_t>(cam.width) * H);
  const double cx = 0.5 * (cam.width - 1), cy = 0.5 * (H - 1);
  const double r2max = cx * cx + cy * cy;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const double r2 = ((u - cx) * (u - cx) + (v - cy) * (v - cy)) / r2max;
      const double g = (1.0 - config.vignetting * r2) * (1.0 + config.gradient * ((u - cx) / (2 * cx))) * config.gain;
      gain[static_cast<std::size_t>(v) * cam.width + u] =
          static_cast<std::uint16_t>(std::clamp(std::lround(g * 256.0), 0L, 65535L));
    }

  noise.resize(static_cast<std::size_t>(cam.width) * H * channels + kNoisePad);
  for (auto& n : noise) n = static_cast<std::int8_t>(std::clamp(std::lround(config.noise_sigma * normal(rng)), -127L, 127L));
}

cv::Mat BeltRenderer::Private::base(double belt_travel) const {
  const auto& cam = config.camera;
  // The belt point seen at column u moved there from u - travel: texture column (u - shift) mod T.
  const double travel_px = belt_travel / cam.mm_per_px;
  long shift = std::lround(std::fmod(travel_px, static_cast<double>(texture_width)));
  if (shift < 0) shift += texture_width;
  const int start = static_cast<int>((texture_width - shift) % texture_width);
  cv::Mat img(cam.height, cam.width, texture.type());
  const int first = std::min(cam.width, texture_width - start);
  texture(cv::Rect(start, 0, first, cam.height)).copyTo(img(cv::Rect(0, 0, first, cam.height)));
  if (first < cam.width)
    texture(cv::Rect(0, 0, cam.width - first, cam.height)).copyTo(img(cv::Rect(first, 0, cam.width - first, cam.height)));
  return img;
}

namespace {

constexpr int kSuper = 4;  // supersampling of piece edges: exact area coverage, unlike cv::LINE_AA

// Coverage [0, 1] of a shape over a pixel rectangle, from a kSuper x kSuper supersampled mask
// (drawn without anti-aliasing) averaged down. `draw` gets the mask and the offset (ROI origin)
// in supersampled fixed-point pixels.
template <class Draw>
cv::Mat coverage(cv::Rect roi, Draw&& draw) {
  cv::Mat mask = cv::Mat::zeros(roi.height * kSuper, roi.width * kSuper, CV_8U);
  draw(mask);
  cv::Mat small;
  cv::resize(mask, small, roi.size(), 0, 0, cv::INTER_AREA);
  cv::Mat a;
  small.convertTo(a, CV_32F, 1.0 / 255.0);
  return a;
}

// Sets the mask pixels whose centres lie inside a convex polygon (vertices in mask pixel
// coordinates, pixel centres at integers): per row, the polygon's span [x0, x1) from its edges.
// OpenCV's cv::fillConvexPoly includes edge pixels on one side and is biased by half a pixel.
void fill_convex(cv::Mat& mask, const std::vector<cv::Point2d>& poly) {
  double ymin = 1e300, ymax = -1e300;
  for (const auto& p : poly) ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  const int r0 = std::max(0, static_cast<int>(std::ceil(ymin))), r1 = std::min(mask.rows - 1, static_cast<int>(std::floor(ymax)));
  for (int r = r0; r <= r1; ++r) {
    double x0 = 1e300, x1 = -1e300;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const auto& a = poly[i];
      const auto& b = poly[(i + 1) % poly.size()];
      if ((a.y <= r && b.y >= r) || (b.y <= r && a.y >= r)) {
        const double x = std::abs(b.y - a.y) < 1e-12 ? std::min(a.x, b.x) : a.x + (r - a.y) * (b.x - a.x) / (b.y - a.y);
        const double xe = std::abs(b.y - a.y) < 1e-12 ? std::max(a.x, b.x) : x;
        x0 = std::min(x0, x), x1 = std::max(x1, xe);
      }
    }
    const int c0 = std::max(0, static_cast<int>(std::ceil(x0))), c1 = std::min(mask.cols, static_cast<int>(std::ceil(x1)));
    if (c1 > c0) std::memset(mask.ptr<std::uint8_t>(r) + c0, 255, static_cast<std::size_t>(c1 - c0));
  }
}

void fill_disc(cv::Mat& mask, cv::Point2d c, double radius) {
  const int r0 = std::max(0, static_cast<int>(std::ceil(c.y - radius))), r1 = std::min(mask.rows - 1, static_cast<int>(std::floor(c.y + radius)));
  for (int r = r0; r <= r1; ++r) {
    const double h = std::sqrt(std::max(0.0, radius * radius - (r - c.y) * (r - c.y)));
    const int c0 = std::max(0, static_cast<int>(std::ceil(c.x - h))), c1 = std::min(mask.cols, static_cast<int>(std::ceil(c.x + h)));
    if (c1 > c0) std::memset(mask.ptr<std::uint8_t>(r) + c0, 255, static_cast<std::size_t>(c1 - c0));
  }
}

// img = img (1 - a) + color a over the ROI.
void blend(cv::Mat& img, cv::Rect roi, const cv::Mat& a, const cv::Scalar& color) {
  cv::Mat part = img(roi);
  const int ch = img.channels();
  for (int r = 0; r < roi.height; ++r) {
    auto* p = part.ptr<std::uint8_t>(r);
    const auto* w = a.ptr<float>(r);
    for (int c = 0; c < roi.width; ++c) {
      if (w[c] <= 0.0f) continue;
      for (int k = 0; k < ch; ++k) {
        const double v = p[c * ch + k] * (1.0 - w[c]) + color[k] * w[c];
        p[c * ch + k] = cv::saturate_cast<std::uint8_t>(v);
      }
    }
  }
}

}  // namespace

void BeltRenderer::Private::draw_piece(cv::Mat& img, const camera::ScenePiece& p) const {
  const auto rgb = rendered_color(p.kind);
  // Each sheet a little lighter or darker than the next (dye lots, dust): +-6 %.
  const double scale = 0.94 + 0.12 * static_cast<double>(mix(config.seed, p.id + 7) >> 11) * 0x1.0p-53;
  const auto& shape = sim::shape_of(p.kind);
  const auto& cam = config.camera;
  const auto c = cam.to_pixel(p.position);
  const double reach = shape.circumradius / cam.mm_per_px + 2.0;
  cv::Rect roi(static_cast<int>(std::floor(c.u - reach)), static_cast<int>(std::floor(c.v - reach)),
               static_cast<int>(std::ceil(2 * reach)) + 1, static_cast<int>(std::ceil(2 * reach)) + 1);
  roi &= cv::Rect(0, 0, img.cols, img.rows);
  if (roi.width <= 0 || roi.height <= 0) return;
  // Supersampled coordinates inside the ROI: pixel centre (u, v) -> kSuper (u - x0 + 0.5) - 0.5.
  auto sup = [&](camera::PixelPoint q) {
    return cv::Point2d(kSuper * (q.u - roi.x + 0.5) - 0.5, kSuper * (q.v - roi.y + 0.5) - 0.5);
  };
  auto polygon = [&](const std::vector<camera::BeltPoint>& outline) {
    std::vector<cv::Point2d> pts;
    for (const auto& b : outline) pts.push_back(sup(cam.to_pixel(b)));
    return pts;
  };
  cv::Mat a;
  if (camera::is_round(p.kind)) {
    const double r = 0.5 * shape.length / cam.mm_per_px;
    a = coverage(roi, [&](cv::Mat& m) { fill_disc(m, sup(c), kSuper * r); });
  } else {
    const auto outline = camera::workpiece_outline(p.kind, p.position, p.angle);
    a = coverage(roi, [&](cv::Mat& m) { fill_convex(m, polygon(outline)); });
  }
  blend(img, roi, a, color(rgb, scale));
  if (p.kind == sim::WorkpieceKind::PcbCable) {
    // Copper traces along the cable: four 1 mm lines inside the polyimide.
    const double cs = std::cos(p.angle), sn = std::sin(p.angle);
    const cv::Mat t = coverage(roi, [&](cv::Mat& m) {
      for (double off : {-4.5, -1.5, 1.5, 4.5}) {
        std::vector<camera::BeltPoint> trace;
        for (auto [lx, ly] : {std::pair{-46.0, off - 0.5}, {46.0, off - 0.5}, {46.0, off + 0.5}, {-46.0, off + 0.5}})
          trace.push_back({p.position.x + cs * lx - sn * ly, p.position.y + sn * lx + cs * ly});
        fill_convex(m, polygon(trace));
      }
    });
    blend(img, roi, t, color(rgb, scale * 0.82));
  }
}

void BeltRenderer::Private::finish(const cv::Mat& work, std::uint64_t frame_index, camera::MutableImageView out) const {
  const auto& cam = config.camera;
  const std::size_t offset = mix(config.seed, frame_index + 11) % kNoisePad;
  const std::int8_t* noise_row = noise.data() + offset;
  for (int v = 0; v < cam.height; ++v) {
    const std::uint8_t* src = work.ptr<std::uint8_t>(v);
    const std::uint16_t* g = gain.data() + static_cast<std::size_t>(v) * cam.width;
    std::uint8_t* dst = out.data + out.stride * static_cast<std::size_t>(v);
    const std::int8_t* n = noise_row + static_cast<std::size_t>(v) * cam.width * channels;
    switch (config.format) {
      case camera::PixelFormat::Mono8:
        for (int u = 0; u < cam.width; ++u) {
          const int val = ((src[u] * g[u] + 128) >> 8) + n[u];
          dst[u] = static_cast<std::uint8_t>(std::clamp(val, 0, 255));
        }
        break;
      case camera::PixelFormat::Rgb8:
        for (int u = 0; u < cam.width; ++u)
          for (int k = 0; k < 3; ++k) {
            const int i = 3 * u + k;
            const int val = ((src[i] * g[u] + 128) >> 8) + n[i];
            dst[i] = static_cast<std::uint8_t>(std::clamp(val, 0, 255));
          }
        break;
      case camera::PixelFormat::Mono16: {
        auto* d16 = reinterpret_cast<std::uint16_t*>(dst);
        for (int u = 0; u < cam.width; ++u) {
          const int val = src[u] * g[u] + 256 * n[u];
          d16[u] = static_cast<std::uint16_t>(std::clamp(val, 0, 65535));
        }
        break;
      }
    }
  }
}

BeltRenderer::BeltRenderer(RenderConfig config) : d_(std::make_unique<Private>()) {
  d_->config = config;
  d_->error = config.validate();
  if (d_->error.ok()) d_->build();
}

BeltRenderer::~BeltRenderer() = default;

const Validation& BeltRenderer::config_error() const noexcept { return d_->error; }
const RenderConfig& BeltRenderer::config() const noexcept { return d_->config; }

namespace {
Validation check_output(const RenderConfig& c, const camera::MutableImageView& out) {
  if (out.width != c.camera.width || out.height != c.camera.height || out.format != c.format)
    return Validation::invalid("out", fmt::format("output must be {} x {} {}, got {} x {} {}", c.camera.width,
                                                  c.camera.height, camera::to_string(c.format), out.width, out.height,
                                                  camera::to_string(out.format)));
  return out.view().validate();
}
}  // namespace

Validation BeltRenderer::render(const std::vector<camera::ScenePiece>& pieces, double belt_travel, double belt_speed,
                                double exposure, std::uint64_t frame_index, camera::MutableImageView out) const {
  if (!d_->error.ok()) return d_->error;
  if (auto v = check_output(d_->config, out); !v.ok()) return v;
  if (auto v = check_range("belt_speed", belt_speed, 0.0, 1e5, "mm/s"); !v.ok()) return v;
  if (auto v = check_range("exposure", exposure, 0.0, 10.0, "s"); !v.ok()) return v;
  const auto& cam = d_->config.camera;
  cv::Mat work = d_->base(belt_travel);
  for (const auto& p : pieces) d_->draw_piece(work, p);

  // Motion blur: box of length L px along the direction of travel, fractional ends.
  const double L = belt_speed * exposure / cam.mm_per_px;
  if (L > 0.05) {
    const int half = static_cast<int>(std::ceil(0.5 * L + 0.5));
    cv::Mat k(1, 2 * half + 1, CV_32F);
    for (int i = -half; i <= half; ++i) {
      const double lo = std::max(i - 0.5, -0.5 * L), hi = std::min(i + 0.5, 0.5 * L);
      k.at<float>(0, i + half) = static_cast<float>(std::max(0.0, hi - lo) / L);
    }
    if (L < 1.0) {  // shorter than a pixel: a two-tap interpolation of the same length
      k = cv::Mat::zeros(1, 3, CV_32F);
      k.at<float>(0, 0) = static_cast<float>(0.5 * L);
      k.at<float>(0, 1) = static_cast<float>(1.0 - L);
      k.at<float>(0, 2) = static_cast<float>(0.5 * L);
    }
    if (std::abs(cam.yaw) < 1e-9) {
      cv::Mat ky = cv::Mat::ones(1, 1, CV_32F);
      cv::sepFilter2D(work, work, -1, k, ky, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    } else {
      // Tilted travel: the same box drawn along the direction of the belt's +x in the image.
      const int n = k.cols;
      cv::Mat k2 = cv::Mat::zeros(n, n, CV_32F);
      const double c = std::cos(cam.yaw), s = std::sin(cam.yaw);
      for (int i = 0; i < n; ++i) {
        const double t = i - half;
        const int x = static_cast<int>(std::lround(half + c * t)), y = static_cast<int>(std::lround(half + s * t));
        k2.at<float>(y, x) += k.at<float>(0, i);
      }
      cv::filter2D(work, work, -1, k2, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
    }
  }
  d_->finish(work, frame_index, out);
  return Validation::valid();
}

camera::Image BeltRenderer::render(const std::vector<camera::ScenePiece>& pieces, double belt_travel,
                                   double belt_speed, double exposure, std::uint64_t frame_index) const {
  if (!d_->error.ok()) return {};
  camera::Image img = camera::Image::zeros(d_->config.camera.width, d_->config.camera.height, d_->config.format);
  if (!render(pieces, belt_travel, belt_speed, exposure, frame_index, img.mutable_view()).ok()) return {};
  return img;
}

Validation BeltRenderer::render_checkerboard(const CheckerboardScene& board, std::uint64_t frame_index,
                                             camera::MutableImageView out) const {
  if (!d_->error.ok()) return d_->error;
  if (auto v = check_output(d_->config, out); !v.ok()) return v;
  if (auto v = board.pattern.validate(); !v.ok()) return v;
  if (auto v = check_range("margin", board.margin, 0.0, 1000.0, "mm"); !v.ok()) return v;
  std::lock_guard<std::mutex> lock(d_->board_mutex);
  const bool cached = !d_->board_work.empty() && d_->board_pattern == board.pattern && d_->board_pose == board.pose &&
                      d_->board_margin == board.margin;
  if (!cached) {
    cv::Mat work = d_->base(0.0);
    const int nx = board.pattern.corners_x(), ny = board.pattern.corners_y();
    const double sq = board.pattern.square;
    const cv::Rect all(0, 0, work.cols, work.rows);
    auto quad = [&](double x0, double y0, double x1, double y1) {
      std::vector<cv::Point2d> q;
      for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}) {
        const auto px = d_->config.camera.to_pixel(camera::board_to_belt(board.pose, {x, y}));
        q.emplace_back(kSuper * (px.u + 0.5) - 0.5, kSuper * (px.v + 0.5) - 0.5);
      }
      return q;
    };
    // Paper, then the dark squares: square (i, j) spans [i, i+1] x [j, j+1] squares, i in [-1, nx-1];
    // exact coverage like the pieces.
    const cv::Mat paper = coverage(all, [&](cv::Mat& m) {
      fill_convex(m, quad(-sq - board.margin, -sq - board.margin, nx * sq + board.margin, ny * sq + board.margin));
    });
    blend(work, all, paper, d_->color({222, 222, 218}, 1.0));
    const cv::Mat dark = coverage(all, [&](cv::Mat& m) {
      for (int j = -1; j < ny; ++j)
        for (int i = -1; i < nx; ++i)
          if (((i + j) & 1) == 0)
            fill_convex(m, quad(i * sq, j * sq, (i + 1) * sq, (j + 1) * sq));
    });
    blend(work, all, dark, d_->color({24, 24, 24}, 1.0));
    d_->board_work = work;
    d_->board_pattern = board.pattern;
    d_->board_pose = board.pose;
    d_->board_margin = board.margin;
  }
  d_->finish(d_->board_work, frame_index, out);
  return Validation::valid();
}

camera::Image BeltRenderer::render_checkerboard(const CheckerboardScene& board, std::uint64_t frame_index) const {
  if (!d_->error.ok()) return {};
  camera::Image img = camera::Image::zeros(d_->config.camera.width, d_->config.camera.height, d_->config.format);
  if (!render_checkerboard(board, frame_index, img.mutable_view()).ok()) return {};
  return img;
}

}  // namespace pickline::vision
