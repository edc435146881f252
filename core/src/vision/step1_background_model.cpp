// Detector step 1: the belt's brightness (lighting, vignetting, belt colour) as a smooth
// polynomial surface per channel, fitted to cell means of the frame by trimmed least squares:
// cells covered by workpieces do not fit the smooth surface and are dropped, iteratively.
// This replaces any fixed threshold on grey levels: the foreground is what differs from the
// frame's own belt, whatever its brightness, colour or lighting.
#include <opencv2/imgproc.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

#include "detector_internal.hpp"

namespace pickline::vision::detail {

namespace {

// Terms x^i y^j with i + j <= degree, ordered by i + j then by j.
int term_count(int degree) { return (degree + 1) * (degree + 2) / 2; }

double ipow(double b, int e) {
  double r = 1.0;
  for (int i = 0; i < e; ++i) r *= b;
  return r;
}

void terms(int degree, double x, double y, double* out) {
  int k = 0;
  for (int d = 0; d <= degree; ++d)
    for (int j = 0; j <= d; ++j) out[k++] = ipow(x, d - j) * ipow(y, j);
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Coefficients of the polynomial in x for a fixed y: p(x) = sum_i a_i x^i.
std::array<double, 5> row_polynomial(const BackgroundModel& m, int c, double y) {
  std::array<double, 5> a{};
  const auto& coef = m.coefficients[static_cast<std::size_t>(c)];
  int k = 0;
  for (int d = 0; d <= m.degree; ++d)
    for (int j = 0; j <= d; ++j) a[static_cast<std::size_t>(d - j)] += coef[static_cast<std::size_t>(k++)] * ipow(y, j);
  return a;
}

}  // namespace

double BackgroundModel::at(int c, double u, double v) const {
  const double x = 2.0 * u / std::max(1.0, width - 1.0) - 1.0;
  const double y = 2.0 * v / std::max(1.0, height - 1.0) - 1.0;
  std::array<double, 15> t{};
  terms(degree, x, y, t.data());
  double s = 0.0;
  for (int k = 0; k < term_count(degree); ++k) s += coefficients[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)] * t[static_cast<std::size_t>(k)];
  return s;
}

namespace {

// The polynomial evaluated on a grid of working-image coordinates u0 + i * step, v0 + j * step
// (CV_32FC(channels)); Horner along each row.
cv::Mat evaluate_grid(const BackgroundModel& m, double u0, double v0, double step, int cols, int rows) {
  cv::Mat out(rows, cols, CV_32FC(m.channels));
  const double sx = 2.0 / std::max(1.0, m.width - 1.0), sy = 2.0 / std::max(1.0, m.height - 1.0);
  for (int r = 0; r < rows; ++r) {
    auto* row = out.ptr<float>(r);
    for (int c = 0; c < m.channels; ++c) {
      const auto a = row_polynomial(m, c, (v0 + r * step) * sy - 1.0);
      for (int q = 0; q < cols; ++q) {
        const double x = (u0 + q * step) * sx - 1.0;
        row[q * m.channels + c] = static_cast<float>(a[0] + x * (a[1] + x * (a[2] + x * (a[3] + x * a[4]))));
      }
    }
  }
  return out;
}

// A smooth surface sampled on a coarse grid and interpolated linearly (cv::resize, whose source
// sample i sits at output coordinate (i + 0.5) * kStep - 0.5): the interpolation error of the
// polynomial over kStep px is far below one grey level, at a small fraction of the cost.
constexpr int kStep = 8;

cv::Mat interpolate(const BackgroundModel& m, double u0, double v0, double step_work, cv::Size size) {
  const int cols = (size.width + kStep - 1) / kStep, rows = (size.height + kStep - 1) / kStep;
  const double first = 0.5 * kStep - 0.5;  // output pixel of grid node 0
  const cv::Mat grid = evaluate_grid(m, u0 + first * step_work, v0 + first * step_work, step_work * kStep, cols, rows);
  cv::Mat out;
  cv::resize(grid, out, cv::Size(cols * kStep, rows * kStep), 0, 0, cv::INTER_LINEAR);
  return out(cv::Rect(0, 0, size.width, size.height)).clone();
}

}  // namespace

cv::Mat BackgroundModel::render(cv::Size size) const {
  cv::Mat f = interpolate(*this, 0.0, 0.0, 1.0, size);
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

cv::Mat BackgroundModel::render_full(cv::Rect roi, double scale) const {
  // Full-resolution pixel U maps to working coordinate (U + 0.5) / scale - 0.5.
  return interpolate(*this, (roi.x + 0.5) / scale - 0.5, (roi.y + 0.5) / scale - 0.5, 1.0 / scale, roi.size());
}

BackgroundModel fit_background(const cv::Mat& work, int cells_across, int degree) {
  BackgroundModel m;
  m.degree = degree;
  m.channels = work.channels();
  m.width = work.cols;
  m.height = work.rows;
  m.coefficients.assign(static_cast<std::size_t>(m.channels), {});

  const int cs = std::max(2, static_cast<int>(std::lround(static_cast<double>(work.cols) / cells_across)));
  const int gw = std::max(1, work.cols / cs), gh = std::max(1, work.rows / cs);
  cv::Mat cells;
  cv::resize(work(cv::Rect(0, 0, gw * cs, gh * cs)), cells, cv::Size(gw, gh), 0, 0, cv::INTER_AREA);
  cv::Mat cellsf;
  cells.convertTo(cellsf, CV_64F);

  const int n = gw * gh, nt = term_count(degree);
  Eigen::MatrixXd A(n, nt);
  Eigen::MatrixXd b(n, m.channels);
  for (int j = 0; j < gh; ++j)
    for (int i = 0; i < gw; ++i) {
      const int k = j * gw + i;
      const double u = (i + 0.5) * cs - 0.5, v = (j + 0.5) * cs - 0.5;
      std::array<double, 15> t{};
      terms(degree, 2.0 * u / std::max(1.0, m.width - 1.0) - 1.0, 2.0 * v / std::max(1.0, m.height - 1.0) - 1.0, t.data());
      for (int q = 0; q < nt; ++q) A(k, q) = t[static_cast<std::size_t>(q)];
      const double* px = cellsf.ptr<double>(j) + i * m.channels;
      for (int c = 0; c < m.channels; ++c) b(k, c) = px[c];
    }

  // Start: cells near the per-channel median (the belt covers most of the frame).
  std::vector<bool> inlier(static_cast<std::size_t>(n), true);
  {
    std::vector<double> med(static_cast<std::size_t>(m.channels));
    for (int c = 0; c < m.channels; ++c) {
      std::vector<double> col(static_cast<std::size_t>(n));
      for (int k = 0; k < n; ++k) col[static_cast<std::size_t>(k)] = b(k, c);
      med[static_cast<std::size_t>(c)] = median_of(col);
    }
    std::vector<double> dev(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      double d = 0.0;
      for (int c = 0; c < m.channels; ++c) d = std::max(d, std::abs(b(k, c) - med[static_cast<std::size_t>(c)]));
      dev[static_cast<std::size_t>(k)] = d;
    }
    const double s = std::max(1.0, 1.4826 * median_of(dev));
    for (int k = 0; k < n; ++k) inlier[static_cast<std::size_t>(k)] = dev[static_cast<std::size_t>(k)] <= 3.0 * s;
  }

  Eigen::MatrixXd coef = Eigen::MatrixXd::Zero(nt, m.channels);
  for (int iter = 0; iter < 8; ++iter) {
    int count = 0;
    for (bool in : inlier) count += in ? 1 : 0;
    if (count < 2 * nt) {  // too few: keep the better half of all cells instead
      std::fill(inlier.begin(), inlier.end(), true);
      count = n;
    }
    Eigen::MatrixXd Ai(count, nt), bi(count, m.channels);
    for (int k = 0, r = 0; k < n; ++k)
      if (inlier[static_cast<std::size_t>(k)]) {
        Ai.row(r) = A.row(k);
        bi.row(r) = b.row(k);
        ++r;
      }
    coef = Ai.colPivHouseholderQr().solve(bi);
    const Eigen::MatrixXd res = A * coef - b;
    std::vector<double> r(static_cast<std::size_t>(n)), rin;
    for (int k = 0; k < n; ++k) {
      r[static_cast<std::size_t>(k)] = res.row(k).cwiseAbs().maxCoeff();
      if (inlier[static_cast<std::size_t>(k)]) rin.push_back(r[static_cast<std::size_t>(k)]);
    }
    const double s = std::max(0.5, 1.4826 * median_of(rin));
    bool changed = false;
    for (int k = 0; k < n; ++k) {
      const bool in = r[static_cast<std::size_t>(k)] <= 3.0 * s;
      changed = changed || in != inlier[static_cast<std::size_t>(k)];
      inlier[static_cast<std::size_t>(k)] = in;
    }
    if (!changed) break;
  }
  for (int c = 0; c < m.channels; ++c)
    for (int q = 0; q < nt; ++q) m.coefficients[static_cast<std::size_t>(c)][static_cast<std::size_t>(q)] = coef(q, c);
  return m;
}

}  // namespace pickline::vision::detail
