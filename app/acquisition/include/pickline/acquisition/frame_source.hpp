#pragma once
//! \file Frame acquisition behind one interface: GigE Vision / GenICam cameras through Aravis
//! (`gige:`), video files and image sequences through OpenCV's VideoCapture (`file:`), folders of
//! images (`dir:`) and USB cameras (`usb:`). Every frame carries the camera's frame id, its
//! timestamp and exposure time; lost frames are counted; the link state (connected, streaming,
//! lost) is reported, never thrown. No Qt, no OpenCV or GLib type in this header.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "pickline/camera/image.hpp"
#include "pickline/common/validation.hpp"

namespace pickline::acquisition {

//! Link state of a source.
enum class LinkState {
  Disconnected,  //!< not open (or closed, or the end of a file was reached)
  Connected,     //!< open, no frame received yet
  Streaming,     //!< frames arriving
  Lost,          //!< was streaming, then no frame for lost_timeout or the camera's control channel was lost
};

//! "disconnected", "connected", "streaming", "lost".
[[nodiscard]] std::string_view to_string(LinkState state) noexcept;

//! One frame.
struct Frame {
  std::uint64_t frame_id{0};           //!< the camera's frame id (GigE Vision 1.x: 16 bits, wraps 65535 -> 1)
  std::uint64_t sequence{0};           //!< frames delivered by this source so far, 0-based
  std::int64_t timestamp_ns{0};        //!< camera timestamp of the exposure start [ns] (files: stream position)
  std::int64_t system_timestamp_ns{0};  //!< host clock (CLOCK_REALTIME) when the frame was complete [ns]
  double exposure{0.0};                //!< exposure time [s], 0 if unknown
  camera::Image image;                 //!< Mono8 or RGB8 pixels
  //! Exposure instant (middle of the exposure) on the camera's clock [s].
  [[nodiscard]] double exposure_instant() const noexcept { return static_cast<double>(timestamp_ns) * 1e-9 + 0.5 * exposure; }
};

//! Counters since open().
struct SourceStats {
  std::uint64_t frames{0};       //!< frames delivered
  std::uint64_t lost{0};         //!< frames the camera sent but that never arrived whole (gaps in the ids + incomplete)
  std::uint64_t incomplete{0};   //!< of these, buffers that arrived incomplete
  std::uint64_t unsupported{0};  //!< frames dropped for an unsupported pixel format
  std::uint64_t errors{0};       //!< other per-frame errors (an unreadable file in a folder)
};

//! Result of one grab().
enum class GrabStatus {
  Frame,        //!< a frame was delivered
  Timeout,      //!< nothing within the timeout (still streaming)
  EndOfStream,  //!< a file or folder has no more frames
  Lost,         //!< the link is lost (see state())
  Error,        //!< a frame could not be used (message in GrabResult::error); the source stays open
};

struct GrabResult {
  GrabStatus status{GrabStatus::Timeout};  //!< what happened
  Frame frame;                             //!< when status == Frame
  std::string error;                       //!< when status is Error or Lost
};

//! What to open.
struct SourceSpec {
  enum class Kind {
    GigE,    //!< a GigE Vision camera: target = IP address, Aravis device id or serial ("" = the first found)
    Video,   //!< a video file or an image sequence pattern such as frame_%04d.png (OpenCV VideoCapture)
    Folder,  //!< every image file of a folder, in name order
    Usb,     //!< a USB camera (V4L2) by index: target = "0", "1", ...
  };
  Kind kind{Kind::GigE};  //!< kind of source
  std::string target;     //!< address / id / path / index
  double frame_rate{0.0};  //!< GigE: set the camera's frame rate [1/s] (0 = leave it); folder: timestamp spacing (0 = 30)
  double lost_timeout{1.0};  //!< no frame for this long while streaming = lost [s], in (0, 3600]
  int packet_size{0};        //!< GigE packet size [bytes] (0 = the camera's)
  //! GigE receive socket buffer [bytes]; 0 = Aravis' automatic size (one payload). A few frames of
  //! slack (the default, 4 MiB; the kernel caps it at net.core.rmem_max) keep a busy host from
  //! dropping packets on loopback.
  int socket_buffer{4 << 20};

  //! "gige:ADDR|ID", "file:PATH", "dir:PATH", "usb:N", or a bare path (folder or file). Error names `option`.
  [[nodiscard]] static std::optional<SourceSpec> parse(std::string_view text, std::string* error = nullptr);
};

//! A source of frames. Not thread-safe: one thread opens, grabs and closes.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  //! Opens the source; a camera not found or a file that cannot be opened is an error (state
  //! stays Disconnected), never an exception.
  [[nodiscard]] virtual Validation open() = 0;
  //! Waits up to timeout [s] for the next frame.
  [[nodiscard]] virtual GrabResult grab(double timeout) = 0;
  //! Stops and releases; state Disconnected. Safe to call twice.
  virtual void close() = 0;
  [[nodiscard]] virtual LinkState state() const = 0;
  [[nodiscard]] virtual SourceStats stats() const = 0;
  //! What is open, e.g. "GigE Vision Aravis-Fake-PICKLINE (127.0.0.1) 1280x1024 Mono8".
  [[nodiscard]] virtual std::string description() const = 0;
};

//! The source for a spec (not opened yet).
[[nodiscard]] std::unique_ptr<FrameSource> make_source(const SourceSpec& spec);

//! GigE Vision frame-id gap: frames missing between two consecutive ids `previous` -> `current`
//! (16-bit ids run 1..65535 and skip 0; larger ids are 64-bit and never wrap).
[[nodiscard]] std::uint64_t missing_between(std::uint64_t previous, std::uint64_t current) noexcept;

}  // namespace pickline::acquisition
