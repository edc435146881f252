// Source specs ("gige:", "file:", "dir:", "usb:") and the factory.
#include <filesystem>

#include "gige_source.hpp"
#include "opencv_sources.hpp"
#include "pickline/acquisition/frame_source.hpp"

namespace pickline::acquisition {

std::string_view to_string(LinkState state) noexcept {
  switch (state) {
    case LinkState::Disconnected:
      return "disconnected";
    case LinkState::Connected:
      return "connected";
    case LinkState::Streaming:
      return "streaming";
    case LinkState::Lost:
      return "lost";
  }
  return "disconnected";
}

std::optional<SourceSpec> SourceSpec::parse(std::string_view text, std::string* error) {
  SourceSpec s;
  auto prefixed = [&](std::string_view p) {
    if (text.substr(0, p.size()) != p) return false;
    s.target = std::string(text.substr(p.size()));
    return true;
  };
  if (prefixed("gige:")) {
    s.kind = Kind::GigE;
  } else if (prefixed("file:")) {
    s.kind = Kind::Video;
  } else if (prefixed("dir:")) {
    s.kind = Kind::Folder;
  } else if (prefixed("usb:")) {
    s.kind = Kind::Usb;
    if (s.target.empty() || s.target.find_first_not_of("0123456789") != std::string::npos) {
      if (error) *error = "usb: needs a camera index such as usb:0, got '" + std::string(text) + "'";
      return std::nullopt;
    }
  } else if (!text.empty()) {
    s.target = std::string(text);
    std::error_code ec;
    s.kind = std::filesystem::is_directory(s.target, ec) ? Kind::Folder : Kind::Video;
  } else {
    if (error) *error = "empty source: use gige:ADDRESS, file:PATH, dir:PATH or usb:N";
    return std::nullopt;
  }
  if (s.kind != Kind::GigE && s.target.empty()) {
    if (error) *error = "source '" + std::string(text) + "' names no path";
    return std::nullopt;
  }
  return s;
}

std::uint64_t missing_between(std::uint64_t previous, std::uint64_t current) noexcept {
  if (previous <= 0xFFFF && current <= 0xFFFF && previous >= 1 && current >= 1) {
    const std::uint64_t steps = (current + 65535 - previous) % 65535;  // ids 1..65535
    return steps == 0 ? 0 : steps - 1;
  }
  return current > previous ? current - previous - 1 : 0;
}

std::unique_ptr<FrameSource> make_source(const SourceSpec& spec) {
  switch (spec.kind) {
    case SourceSpec::Kind::GigE:
      return std::make_unique<detail::GigESource>(spec);
    case SourceSpec::Kind::Video:
    case SourceSpec::Kind::Usb:
      return std::make_unique<detail::VideoSource>(spec);
    case SourceSpec::Kind::Folder:
      return std::make_unique<detail::FolderSource>(spec);
  }
  return nullptr;
}

}  // namespace pickline::acquisition
