// GigE Vision / GenICam acquisition through Aravis 0.8. On loopback (the camera simulator) two
// settings matter (shared/notes/vision-cameras.md): the packet socket disabled and the socket
// buffer sized automatically; both are set for every camera, they cost nothing on a real NIC.
#include <arv.h>

#include <opencv2/imgproc.hpp>

#include <fmt/format.h>

#include <cstring>
#include <ctime>

#include "gige_source.hpp"

namespace pickline::acquisition::detail {

namespace {

constexpr int kBuffers = 16;

std::string take_error(GError*& e) {
  std::string m = e != nullptr ? e->message : "unknown error";
  g_clear_error(&e);
  return m;
}

void on_control_lost(ArvDevice*, gpointer user) { static_cast<GigESource*>(user)->control_lost = true; }

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

std::string discovered_devices() {
  arv_update_device_list();
  std::string list;
  const unsigned n = arv_get_n_devices();
  for (unsigned i = 0; i < n; ++i) {
    const char* id = arv_get_device_id(i);
    const char* addr = arv_get_device_address(i);
    list += fmt::format("{}{} ({})", list.empty() ? "" : ", ", id ? id : "?", addr ? addr : "?");
  }
  return list.empty() ? "none" : list;
}

}  // namespace

Validation GigESource::open() {
  close();
  GError* error = nullptr;
  const char* name = spec_.target.empty() ? nullptr : spec_.target.c_str();
  camera_ = arv_camera_new(name, &error);
  if (camera_ == nullptr) {
    const std::string why = take_error(error);
    return Validation::invalid("source", fmt::format("GigE Vision camera '{}' not found ({}); cameras discovered: {}",
                                                     spec_.target.empty() ? "<first>" : spec_.target, why,
                                                     discovered_devices()));
  }
  if (!arv_camera_is_gv_device(camera_)) {
    close();
    return Validation::invalid("source", fmt::format("'{}' is not a GigE Vision camera", spec_.target));
  }
  arv_camera_gv_set_stream_options(camera_, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
  if (spec_.packet_size > 0) {
    arv_camera_gv_set_packet_size(camera_, spec_.packet_size, &error);
    if (error) {
      const std::string why = take_error(error);
      close();
      return Validation::invalid("packet_size", fmt::format("cannot set packet size {}: {}", spec_.packet_size, why));
    }
  }
  if (spec_.frame_rate > 0) {
    arv_camera_set_frame_rate(camera_, spec_.frame_rate, &error);
    if (error) {
      const std::string why = take_error(error);
      close();
      return Validation::invalid("frame_rate", fmt::format("cannot set frame rate {} /s: {}", spec_.frame_rate, why));
    }
  }
  arv_camera_set_acquisition_mode(camera_, ARV_ACQUISITION_MODE_CONTINUOUS, &error);
  g_clear_error(&error);
  exposure_ = arv_camera_get_exposure_time(camera_, &error) * 1e-6;
  if (error) exposure_ = 0.0, g_clear_error(&error);
  const gint payload = static_cast<gint>(arv_camera_get_payload(camera_, &error));
  if (error || payload <= 0) {
    const std::string why = error ? take_error(error) : "payload 0";
    close();
    return Validation::invalid("source", fmt::format("camera '{}': cannot read the payload size: {}", spec_.target, why));
  }
  stream_ = arv_camera_create_stream(camera_, nullptr, nullptr, &error);
  if (stream_ == nullptr) {
    const std::string why = take_error(error);
    close();
    return Validation::invalid("source", fmt::format("camera '{}': cannot open the stream: {}", spec_.target, why));
  }
  if (ARV_IS_GV_STREAM(stream_)) {
    if (spec_.socket_buffer > 0)
      g_object_set(stream_, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_FIXED, "socket-buffer-size",
                   std::max(spec_.socket_buffer, 2 * payload), nullptr);
    else
      g_object_set(stream_, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO, nullptr);
  }
  for (int i = 0; i < kBuffers; ++i) arv_stream_push_buffer(stream_, arv_buffer_new(static_cast<size_t>(payload), nullptr));
  g_signal_connect(arv_camera_get_device(camera_), "control-lost", G_CALLBACK(on_control_lost), this);

  gint x = 0, y = 0, w = 0, h = 0;
  arv_camera_get_region(camera_, &x, &y, &w, &h, &error);
  g_clear_error(&error);
  const char* format = arv_camera_get_pixel_format_as_string(camera_, &error);
  g_clear_error(&error);
  const char* id = arv_camera_get_device_id(camera_, &error);
  g_clear_error(&error);
  description_ = fmt::format("GigE Vision {} {}x{} {}", id ? id : spec_.target, w, h, format ? format : "?");

  arv_camera_start_acquisition(camera_, &error);
  if (error) {
    const std::string why = take_error(error);
    close();
    return Validation::invalid("source", fmt::format("camera '{}': cannot start acquisition: {}", spec_.target, why));
  }
  stats_ = {};
  have_id_ = false;
  pending_failures_ = 0;
  control_lost = false;
  state_ = LinkState::Connected;
  last_frame_ = std::chrono::steady_clock::now();
  return Validation::valid();
}

GrabResult GigESource::grab(double timeout) {
  GrabResult r;
  if (stream_ == nullptr || state_ == LinkState::Disconnected) {
    r.status = GrabStatus::Lost;
    r.error = "the source is not open";
    return r;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  while (true) {
    const auto now = std::chrono::steady_clock::now();
    const double since = std::chrono::duration<double>(now - last_frame_).count();
    if (control_lost || (state_ == LinkState::Streaming && since > spec_.lost_timeout) ||
        (state_ == LinkState::Connected && since > std::max(spec_.lost_timeout, 5.0))) {
      state_ = LinkState::Lost;
      r.status = GrabStatus::Lost;
      r.error = control_lost ? fmt::format("camera control channel lost ({})", description_)
                             : fmt::format("no frame for {:.1f} s ({})", since, description_);
      return r;
    }
    if (now >= deadline) {
      r.status = GrabStatus::Timeout;
      return r;
    }
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    const auto wait_us = std::min(left, std::chrono::microseconds(100000));
    ArvBuffer* buffer = arv_stream_timeout_pop_buffer(stream_, static_cast<guint64>(std::max<long long>(1, wait_us.count())));
    if (buffer == nullptr) continue;
    const std::uint64_t id = arv_buffer_get_frame_id(buffer);
    if (arv_buffer_get_status(buffer) != ARV_BUFFER_STATUS_SUCCESS) {
      // An incomplete frame: its id may be unknown (0); it is counted when the next whole frame
      // shows the gap (and at least once per failure).
      ++pending_failures_;
      ++stats_.incomplete;
      arv_stream_push_buffer(stream_, buffer);
      continue;
    }
    if (have_id_) stats_.lost += std::max<std::uint64_t>(missing_between(last_id_, id), pending_failures_);
    else stats_.lost += pending_failures_;
    pending_failures_ = 0;
    have_id_ = true;
    last_id_ = id;
    last_frame_ = std::chrono::steady_clock::now();
    state_ = LinkState::Streaming;
    const ArvPixelFormat pf = arv_buffer_get_image_pixel_format(buffer);
    const int w = arv_buffer_get_image_width(buffer), h = arv_buffer_get_image_height(buffer);
    size_t size = 0;
    const auto* data = static_cast<const std::uint8_t*>(arv_buffer_get_image_data(buffer, &size));
    Frame f;
    f.frame_id = id;
    f.timestamp_ns = static_cast<std::int64_t>(arv_buffer_get_timestamp(buffer));
    const auto sys = arv_buffer_get_system_timestamp(buffer);
    f.system_timestamp_ns = sys != 0 ? static_cast<std::int64_t>(sys) : realtime_ns();
    f.exposure = exposure_;
    std::string problem;
    const std::size_t pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    if (pf == ARV_PIXEL_FORMAT_MONO_8 && size >= pixels) {
      f.image = camera::copy_image({data, w, h, static_cast<std::size_t>(w), camera::PixelFormat::Mono8});
    } else if (pf == ARV_PIXEL_FORMAT_RGB_8_PACKED && size >= 3 * pixels) {
      f.image = camera::copy_image({data, w, h, static_cast<std::size_t>(3 * w), camera::PixelFormat::Rgb8});
    } else if ((pf == ARV_PIXEL_FORMAT_BGR_8_PACKED && size >= 3 * pixels) ||
               ((pf == ARV_PIXEL_FORMAT_BAYER_RG_8 || pf == ARV_PIXEL_FORMAT_BAYER_GR_8 || pf == ARV_PIXEL_FORMAT_BAYER_GB_8 ||
                 pf == ARV_PIXEL_FORMAT_BAYER_BG_8) && size >= pixels)) {
      // OpenCV names Bayer patterns by the 2x2 block starting at the second row and column.
      int code = cv::COLOR_BGR2RGB;
      if (pf == ARV_PIXEL_FORMAT_BAYER_RG_8) code = cv::COLOR_BayerBG2RGB;
      if (pf == ARV_PIXEL_FORMAT_BAYER_GR_8) code = cv::COLOR_BayerGB2RGB;
      if (pf == ARV_PIXEL_FORMAT_BAYER_GB_8) code = cv::COLOR_BayerGR2RGB;
      if (pf == ARV_PIXEL_FORMAT_BAYER_BG_8) code = cv::COLOR_BayerRG2RGB;
      const bool bayer = pf != ARV_PIXEL_FORMAT_BGR_8_PACKED;
      const cv::Mat src(h, w, bayer ? CV_8UC1 : CV_8UC3, const_cast<std::uint8_t*>(data));
      f.image = camera::Image::zeros(w, h, camera::PixelFormat::Rgb8);
      cv::Mat dst(h, w, CV_8UC3, f.image.data.data());
      cv::cvtColor(src, dst, code);
    } else {
      problem = fmt::format("unsupported pixel format 0x{:08x}{} ({} x {} px, {} bytes): supported are Mono8, RGB8, BGR8 "
                            "and Bayer 8-bit",
                            static_cast<unsigned>(pf), pf == ARV_PIXEL_FORMAT_MONO_16 ? " (Mono16)" : "", w, h, size);
    }
    arv_stream_push_buffer(stream_, buffer);
    if (!problem.empty()) {
      ++stats_.unsupported;
      r.status = GrabStatus::Error;
      r.error = problem;
      return r;
    }
    f.sequence = stats_.frames++;
    r.status = GrabStatus::Frame;
    r.frame = std::move(f);
    return r;
  }
}

void GigESource::close() {
  if (camera_ != nullptr) {
    GError* error = nullptr;
    if (stream_ != nullptr) arv_camera_stop_acquisition(camera_, &error);
    g_clear_error(&error);
    g_signal_handlers_disconnect_by_data(arv_camera_get_device(camera_), this);
  }
  if (stream_ != nullptr) g_object_unref(stream_);
  stream_ = nullptr;
  if (camera_ != nullptr) g_object_unref(camera_);
  camera_ = nullptr;
  state_ = LinkState::Disconnected;
}

}  // namespace pickline::acquisition::detail
