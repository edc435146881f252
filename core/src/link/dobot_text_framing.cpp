// Dobot text layer, stream level: cutting the byte stream into requests (ended by the ')' that
// closes the parameter list) and replies (ended by the ';' after the echo), with bounded
// buffers. A bad or oversized frame is dropped up to its end and reported; the next one parses.
#include <fmt/format.h>

#include <algorithm>

#include "pickline/link/dobot_text.hpp"

namespace pickline::link {

namespace {

bool is_name_char(char c) noexcept {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}
bool is_request_separator(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ';' || c == '\0';
}
bool is_reply_separator(char c) noexcept {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\0';
}

}  // namespace

// ---------------------------------------------------------------- requests (server side)

DobotRequestDecoder::DobotRequestDecoder(std::size_t max_request)
    : max_(std::max<std::size_t>(max_request, 16)) {
  pending_.reserve(max_);
}

void DobotRequestDecoder::reset() {
  pending_.clear();
  in_params_ = name_done_ = discarding_ = false;
  depth_ = 0;
  discarded_ = 0;
  discard_excerpt_.clear();
  stats_ = {};
}

void DobotRequestDecoder::fault(FaultKind kind, std::string reason, std::string_view dropped,
                                DecodeBatch<DobotRequest>& out) {
  StreamFault f;
  f.kind = kind;
  f.dropped = dropped.size();
  f.reason = std::move(reason);
  f.excerpt = printable_excerpt(dropped);
  ++stats_.faults;
  stats_.dropped_bytes += f.dropped;
  out.faults.push_back(std::move(f));
}

void DobotRequestDecoder::feed(std::string_view bytes, DecodeBatch<DobotRequest>& out) {
  stats_.bytes += bytes.size();
  for (const char c : bytes) {
    if (discarding_) {
      ++discarded_;
      if (discard_excerpt_.size() < 64) discard_excerpt_.push_back(c);
      if (c == ')' || c == '\n') {
        StreamFault f;
        f.kind = discard_kind_;
        f.dropped = discarded_;
        f.reason = discard_reason_;
        f.excerpt = printable_excerpt(discard_excerpt_);
        ++stats_.faults;
        stats_.dropped_bytes += discarded_;
        out.faults.push_back(std::move(f));
        discarding_ = false;
        discarded_ = 0;
        discard_excerpt_.clear();
      }
      continue;
    }
    if (pending_.empty() && is_request_separator(c)) continue;
    pending_.push_back(c);
    bool bad = false;
    std::string why;
    if (!in_params_) {
      if (c == '(') {
        in_params_ = true;
      } else if (c == ' ' || c == '\t') {
        name_done_ = true;
      } else if (!is_name_char(c) || name_done_) {
        bad = true;
        why = fmt::format(
            "request starts with '{}': a command name holds only letters, digits and '_' "
            "and is followed by '('",
            printable_excerpt(pending_));
      }
    } else if (c == '{' || c == '[') {
      ++depth_;
    } else if (c == '}' || c == ']') {
      depth_ = std::max(0, depth_ - 1);
    } else if (c == '\n') {
      bad = true;
      why = "request has a line end inside its parameter list";
    } else if (c == ')' && depth_ == 0) {
      auto parsed = parse_request(pending_);
      if (parsed.ok()) {
        ++stats_.messages;
        out.messages.push_back(std::move(*parsed.value));
      } else {
        fault(FaultKind::Malformed, parsed.error, pending_, out);
      }
      pending_.clear();
      in_params_ = name_done_ = false;
      depth_ = 0;
      continue;
    }
    if (bad) {
      // Drop what we have; if the offending byte already ends a frame, report at once.
      if (c == ')' || c == '\n') {
        fault(FaultKind::Malformed, why, pending_, out);
      } else {
        discarding_ = true;
        discard_kind_ = FaultKind::Malformed;
        discard_reason_ = why;
        discarded_ = pending_.size();
        discard_excerpt_ = pending_.substr(0, 64);
      }
      pending_.clear();
      in_params_ = name_done_ = false;
      depth_ = 0;
      continue;
    }
    if (pending_.size() >= max_) {
      discarding_ = true;
      discard_kind_ = FaultKind::Oversized;
      discard_reason_ = fmt::format("request longer than {} bytes without its closing ')'", max_);
      discarded_ = pending_.size();
      discard_excerpt_ = pending_.substr(0, 64);
      pending_.clear();
      in_params_ = name_done_ = false;
      depth_ = 0;
    }
  }
}

// ---------------------------------------------------------------- replies (client side)

DobotReplyDecoder::DobotReplyDecoder(std::size_t max_reply) : max_(std::max<std::size_t>(max_reply, 16)) {
  pending_.reserve(max_);
}

void DobotReplyDecoder::reset() {
  pending_.clear();
  depth_ = 0;
  discarding_ = false;
  discarded_ = 0;
  discard_excerpt_.clear();
  stats_ = {};
}

void DobotReplyDecoder::feed(std::string_view bytes, DecodeBatch<DobotReply>& out) {
  stats_.bytes += bytes.size();
  for (const char c : bytes) {
    if (discarding_) {
      ++discarded_;
      if (discard_excerpt_.size() < 64) discard_excerpt_.push_back(c);
      if (c == ';') {
        StreamFault f;
        f.kind = FaultKind::Oversized;
        f.dropped = discarded_;
        f.reason = fmt::format("reply longer than {} bytes without its closing ';'", max_);
        f.excerpt = printable_excerpt(discard_excerpt_);
        ++stats_.faults;
        stats_.dropped_bytes += discarded_;
        out.faults.push_back(std::move(f));
        discarding_ = false;
        discarded_ = 0;
        discard_excerpt_.clear();
      }
      continue;
    }
    if (pending_.empty() && is_reply_separator(c)) continue;
    pending_.push_back(c);
    if (c == '{' || c == '[' || c == '(') {
      ++depth_;
    } else if (c == '}' || c == ']' || c == ')') {
      depth_ = std::max(0, depth_ - 1);
    } else if (c == ';' && depth_ == 0) {
      auto parsed = parse_reply(pending_);
      if (parsed.ok()) {
        ++stats_.messages;
        out.messages.push_back(std::move(*parsed.value));
      } else {
        StreamFault f;
        f.kind = FaultKind::Malformed;
        f.dropped = pending_.size();
        f.reason = parsed.error;
        f.excerpt = printable_excerpt(pending_);
        ++stats_.faults;
        stats_.dropped_bytes += f.dropped;
        out.faults.push_back(std::move(f));
      }
      pending_.clear();
      depth_ = 0;
      continue;
    }
    if (pending_.size() >= max_) {
      discarding_ = true;
      discarded_ = pending_.size();
      discard_excerpt_ = pending_.substr(0, 64);
      pending_.clear();
      depth_ = 0;
    }
  }
}

}  // namespace pickline::link
