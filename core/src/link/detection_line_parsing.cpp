// Detection lines `id,kind,x_mm,y_mm,angle_deg,encoder_count`: one parse per line with a reason
// per rejected field, and the stream decoder that cuts lines (LF, CR LF or CR; line numbers count
// every terminator, a CR LF pair once) and counts what it saw.
#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "pickline/link/detections.hpp"
#include "pickline/link/dobot_text.hpp"

namespace pickline::link {

namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool kind_char(char c) noexcept {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
         c == '-';
}

DetectionParse reject(DetectionError e, const char* field, std::string message, std::string_view line) {
  DetectionParse out;
  DetectionFault f;
  f.error = e;
  f.field = field;
  f.message = std::move(message);
  f.excerpt = printable_excerpt(line);
  out.fault = std::move(f);
  return out;
}

template <class Int>
bool parse_integer(std::string_view s, Int& v) noexcept {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return false;
  }
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc{} && ptr == s.data() + s.size();
}

}  // namespace

const char* to_string(DetectionError error) noexcept {
  switch (error) {
    case DetectionError::TooLong:
      return "too_long";
    case DetectionError::FieldCount:
      return "field_count";
    case DetectionError::BadId:
      return "bad_id";
    case DetectionError::BadKind:
      return "bad_kind";
    case DetectionError::BadNumber:
      return "bad_number";
    case DetectionError::OutOfRange:
      return "out_of_range";
    case DetectionError::BadEncoder:
      return "bad_encoder";
  }
  return "unknown";
}

DetectionParse parse_detection_line(std::string_view line) {
  if (line.size() > kDetectionMaxLine)
    return reject(
        DetectionError::TooLong, "",
        fmt::format("detection line is {} bytes long, at most {} allowed", line.size(), kDetectionMaxLine),
        line);
  std::array<std::string_view, 6> f{};
  std::size_t count = 0;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      if (count < f.size()) f[count] = trim(line.substr(start, i - start));
      ++count;
      start = i + 1;
    }
  }
  if (count != 6)
    return reject(
        DetectionError::FieldCount, "",
        fmt::format("detection line must have 6 fields id,kind,x_mm,y_mm,angle_deg,encoder_count, got {}",
                    count),
        line);
  Detection d;
  if (!parse_integer(f[0], d.id) || (!f[0].empty() && f[0].front() == '-'))
    return reject(DetectionError::BadId, "id",
                  fmt::format("id must be an unsigned 64-bit integer, got '{}'", printable_excerpt(f[0])),
                  line);
  if (f[1].empty() || f[1].size() > kDetectionMaxKind)
    return reject(DetectionError::BadKind, "kind",
                  fmt::format("kind must be 1..{} characters, got {} ('{}')", kDetectionMaxKind, f[1].size(),
                              printable_excerpt(f[1])),
                  line);
  for (char c : f[1])
    if (!kind_char(c))
      return reject(DetectionError::BadKind, "kind",
                    fmt::format("kind may only hold letters, digits, '_', '.' and '-', got '{}'",
                                printable_excerpt(f[1])),
                    line);
  d.kind = std::string(f[1]);
  static constexpr const char* names[] = {"x_mm", "y_mm", "angle_deg"};
  double values[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < 3; ++i) {
    const std::string_view s = f[static_cast<std::size_t>(i) + 2];
    const auto parsed = parse_number(s);
    if (!parsed)
      return reject(
          DetectionError::BadNumber, names[i],
          fmt::format("{} must be a finite decimal number, got '{}'", names[i], printable_excerpt(s)), line);
    const double v = *parsed;
    const double bound = i == 2 ? kDetectionMaxAngleDeg : kDetectionMaxCoordinate;
    if (!std::isfinite(v) || std::abs(v) > bound)
      return reject(DetectionError::OutOfRange, names[i],
                    fmt::format("{} must be finite with |value| <= {:g}, got {}", names[i], bound,
                                printable_excerpt(s)),
                    line);
    values[i] = v;
  }
  d.x = values[0];
  d.y = values[1];
  d.angle = values[2] * kRadPerDeg;
  if (!parse_integer(f[5], d.encoder_count))
    return reject(
        DetectionError::BadEncoder, "encoder_count",
        fmt::format("encoder_count must be a signed 64-bit integer, got '{}'", printable_excerpt(f[5])),
        line);
  DetectionParse out;
  out.detection = std::move(d);
  return out;
}

std::string format_detection_line(const Detection& d) {
  return fmt::format("{},{},{},{},{},{}\n", d.id, d.kind, format_number(d.x), format_number(d.y),
                     format_number(d.angle / kRadPerDeg), d.encoder_count);
}

DetectionStreamDecoder::DetectionStreamDecoder() { pending_.reserve(kDetectionMaxLine); }

void DetectionStreamDecoder::reset() {
  pending_.clear();
  discarding_ = false;
  last_was_cr_ = false;
  line_number_ = 0;
  stats_ = {};
}

void DetectionStreamDecoder::drop_pending() noexcept {
  pending_.clear();
  discarding_ = false;
  last_was_cr_ = false;
}

void DetectionStreamDecoder::line(std::string_view text, std::vector<Detection>& out,
                                  std::vector<DetectionFault>& faults) {
  const std::string_view t = trim(text);
  if (t.empty()) return;
  ++stats_.lines;
  if (t == kDetectionHeader) {
    ++stats_.headers;
    return;
  }
  auto parsed = parse_detection_line(t);
  if (parsed.detection) {
    ++stats_.detections;
    out.push_back(std::move(*parsed.detection));
    return;
  }
  ++stats_.malformed;
  ++stats_.by_error[static_cast<std::size_t>(parsed.fault->error)];
  parsed.fault->line_number = line_number_;
  faults.push_back(std::move(*parsed.fault));
}

void DetectionStreamDecoder::feed(std::string_view bytes, std::vector<Detection>& out,
                                  std::vector<DetectionFault>& faults) {
  for (const char c : bytes) {
    if (c == '\n' && last_was_cr_) {  // second half of CR LF
      last_was_cr_ = false;
      continue;
    }
    last_was_cr_ = c == '\r';
    if (c == '\r' || c == '\n') {
      ++line_number_;
      if (discarding_) {
        discarding_ = false;
        continue;
      }
      line(pending_, out, faults);
      pending_.clear();
      continue;
    }
    if (discarding_) continue;
    pending_.push_back(c);
    if (pending_.size() > kDetectionMaxLine) {
      ++stats_.lines;
      ++stats_.malformed;
      ++stats_.by_error[static_cast<std::size_t>(DetectionError::TooLong)];
      DetectionFault f;
      f.error = DetectionError::TooLong;
      f.line_number = line_number_ + 1;
      f.message =
          fmt::format("detection line longer than {} bytes (dropped up to its end)", kDetectionMaxLine);
      f.excerpt = printable_excerpt(pending_);
      faults.push_back(std::move(f));
      pending_.clear();
      discarding_ = true;
    }
  }
}

}  // namespace pickline::link
