// Remote Ethernet line framing: CR, LF or CR LF end a line; empty lines are skipped (so CR LF is
// one terminator even when split across reads); a line longer than the bound is dropped up to
// its terminator.
#include <fmt/format.h>

#include <algorithm>

#include "pickline/link/epson_remote.hpp"

namespace pickline::link {

LineDecoder::LineDecoder(std::size_t max_line) : max_(std::max<std::size_t>(max_line, 8)) {
  pending_.reserve(max_);
}

void LineDecoder::reset() {
  pending_.clear();
  discarding_ = false;
  discarded_ = 0;
  discard_excerpt_.clear();
  stats_ = {};
}

void LineDecoder::feed(std::string_view bytes, DecodeBatch<std::string>& out) {
  stats_.bytes += bytes.size();
  for (const char c : bytes) {
    const bool end = c == '\r' || c == '\n';
    if (discarding_) {
      if (!end) {
        ++discarded_;
        if (discard_excerpt_.size() < 64) discard_excerpt_.push_back(c);
        continue;
      }
      StreamFault f;
      f.kind = FaultKind::Oversized;
      f.dropped = discarded_;
      f.reason = fmt::format("line longer than {} bytes", max_);
      f.excerpt = printable_excerpt(discard_excerpt_);
      ++stats_.faults;
      stats_.dropped_bytes += discarded_;
      out.faults.push_back(std::move(f));
      discarding_ = false;
      discarded_ = 0;
      discard_excerpt_.clear();
      continue;
    }
    if (end) {
      if (!pending_.empty()) {
        ++stats_.messages;
        out.messages.push_back(pending_);
        pending_.clear();
      }
      continue;
    }
    pending_.push_back(c);
    if (pending_.size() > max_) {
      discarding_ = true;
      discarded_ = pending_.size();
      discard_excerpt_ = pending_.substr(0, 64);
      pending_.clear();
    }
  }
}

}  // namespace pickline::link
