// Files, image sequences, USB cameras (cv::VideoCapture) and image folders (pickline_vision's
// image reader) as frame sources. Timestamps: the stream position (files), the host clock (USB),
// index / rate (folders).
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>

#include "opencv_sources.hpp"
#include "pickline/vision/image_io.hpp"

namespace pickline::acquisition::detail {

namespace {
std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}
}  // namespace

VideoSource::VideoSource(SourceSpec spec) : spec_(std::move(spec)) {}
VideoSource::~VideoSource() { VideoSource::close(); }

Validation VideoSource::open() {
  close();
  capture_ = std::make_unique<cv::VideoCapture>();
  bool ok = false;
  try {
    if (spec_.kind == SourceSpec::Kind::Usb) {
      ok = capture_->open(std::stoi(spec_.target), cv::CAP_V4L2);
    } else {
      std::error_code ec;
      const bool pattern = spec_.target.find('%') != std::string::npos;
      if (!pattern && !std::filesystem::exists(spec_.target, ec))
        return Validation::invalid("source", fmt::format("cannot open video '{}': no such file", spec_.target));
      ok = capture_->open(spec_.target, cv::CAP_ANY);
    }
  } catch (const cv::Exception& e) {
    return Validation::invalid("source", fmt::format("cannot open '{}': {}", spec_.target, e.what()));
  }
  if (!ok || !capture_->isOpened()) {
    capture_.reset();
    return Validation::invalid("source", spec_.kind == SourceSpec::Kind::Usb
                                             ? fmt::format("USB camera {} not found (V4L2)", spec_.target)
                                             : fmt::format("cannot open video '{}': not a format OpenCV can decode",
                                                           spec_.target));
  }
  fps_ = capture_->get(cv::CAP_PROP_FPS);
  description_ = fmt::format("{} {} {}x{} {:.3g} fps", spec_.kind == SourceSpec::Kind::Usb ? "USB camera" : "video",
                             spec_.target, static_cast<int>(capture_->get(cv::CAP_PROP_FRAME_WIDTH)),
                             static_cast<int>(capture_->get(cv::CAP_PROP_FRAME_HEIGHT)), fps_);
  stats_ = {};
  state_ = LinkState::Connected;
  return Validation::valid();
}

GrabResult VideoSource::grab(double) {
  GrabResult r;
  if (!capture_) {
    r.status = GrabStatus::Lost;
    r.error = "the source is not open";
    return r;
  }
  cv::Mat m;
  bool ok = false;
  try {
    ok = capture_->read(m);
  } catch (const cv::Exception& e) {
    ok = false;
    r.error = e.what();
  }
  if (!ok || m.empty()) {
    if (spec_.kind == SourceSpec::Kind::Usb) {
      state_ = LinkState::Lost;
      r.status = GrabStatus::Lost;
      r.error = fmt::format("USB camera {} stopped delivering frames", spec_.target);
    } else {
      state_ = LinkState::Disconnected;
      r.status = GrabStatus::EndOfStream;
    }
    return r;
  }
  state_ = LinkState::Streaming;
  Frame f;
  f.sequence = stats_.frames++;
  const double pos = capture_->get(cv::CAP_PROP_POS_FRAMES);
  f.frame_id = pos >= 1 ? static_cast<std::uint64_t>(pos) - 1 : f.sequence;
  const double msec = capture_->get(cv::CAP_PROP_POS_MSEC);
  f.system_timestamp_ns = realtime_ns();
  if (spec_.kind == SourceSpec::Kind::Usb) f.timestamp_ns = f.system_timestamp_ns;
  else if (msec > 0 || f.sequence == 0) f.timestamp_ns = static_cast<std::int64_t>(std::llround(msec * 1e6));
  else f.timestamp_ns = static_cast<std::int64_t>(std::llround(static_cast<double>(f.sequence) * 1e9 / (fps_ > 0 ? fps_ : 30.0)));
  cv::Mat rgb;
  if (m.channels() == 1) {
    rgb = m;
    f.image = camera::copy_image({rgb.data, rgb.cols, rgb.rows, rgb.step[0], camera::PixelFormat::Mono8});
  } else {
    cv::cvtColor(m, rgb, m.channels() == 4 ? cv::COLOR_BGRA2RGB : cv::COLOR_BGR2RGB);
    f.image = camera::copy_image({rgb.data, rgb.cols, rgb.rows, rgb.step[0], camera::PixelFormat::Rgb8});
  }
  r.status = GrabStatus::Frame;
  r.frame = std::move(f);
  return r;
}

void VideoSource::close() {
  if (capture_) capture_->release();
  capture_.reset();
  state_ = LinkState::Disconnected;
}

Validation FolderSource::open() {
  close();
  std::error_code ec;
  if (!std::filesystem::is_directory(spec_.target, ec))
    return Validation::invalid("source", fmt::format("image folder '{}' does not exist", spec_.target));
  files_.clear();
  for (const auto& e : std::filesystem::directory_iterator(spec_.target, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff" ||
        ext == ".pgm" || ext == ".ppm" || ext == ".pnm")
      files_.push_back(e.path());
  }
  std::sort(files_.begin(), files_.end());
  if (files_.empty())
    return Validation::invalid("source", fmt::format("image folder '{}' holds no image files", spec_.target));
  next_ = 0;
  stats_ = {};
  description_ = fmt::format("folder {} ({} images)", spec_.target, files_.size());
  state_ = LinkState::Connected;
  return Validation::valid();
}

GrabResult FolderSource::grab(double) {
  GrabResult r;
  if (state_ == LinkState::Disconnected) {
    r.status = next_ >= files_.size() && !files_.empty() ? GrabStatus::EndOfStream : GrabStatus::Lost;
    if (r.status == GrabStatus::Lost) r.error = "the source is not open";
    return r;
  }
  if (next_ >= files_.size()) {
    state_ = LinkState::Disconnected;
    r.status = GrabStatus::EndOfStream;
    return r;
  }
  const auto& path = files_[next_];
  const std::uint64_t index = next_++;
  auto loaded = vision::load_image(path);
  if (!loaded.ok()) {
    ++stats_.errors;
    r.status = GrabStatus::Error;
    r.error = loaded.error.message;
    return r;
  }
  state_ = LinkState::Streaming;
  Frame f;
  f.frame_id = index;
  f.sequence = stats_.frames++;
  const double rate = spec_.frame_rate > 0 ? spec_.frame_rate : 30.0;
  f.timestamp_ns = static_cast<std::int64_t>(std::llround(static_cast<double>(index) * 1e9 / rate));
  f.system_timestamp_ns = realtime_ns();
  f.image = std::move(loaded.image);
  r.status = GrabStatus::Frame;
  r.frame = std::move(f);
  return r;
}

void FolderSource::close() { state_ = LinkState::Disconnected; }

}  // namespace pickline::acquisition::detail
