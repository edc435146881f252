// Shared helpers of the codecs: fault names and printable excerpts of dropped bytes.
#include "pickline/link/codec_types.hpp"

#include <fmt/format.h>

namespace pickline::link {

const char* to_string(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::Oversized:
      return "oversized";
    case FaultKind::Malformed:
      return "malformed";
    case FaultKind::Resync:
      return "resync";
  }
  return "unknown";
}

std::string printable_excerpt(std::string_view bytes, std::size_t max) {
  std::string out;
  for (char ch : bytes.substr(0, max)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c < 0x7f && c != '\\')
      out.push_back(ch);
    else
      out += fmt::format("\\x{:02x}", c);
  }
  return out;
}

}  // namespace pickline::link
