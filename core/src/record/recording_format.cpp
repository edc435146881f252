// The recording file (docs/recording.md): framing, CRC-32, buffered append with write(2), and a
// reader that keeps every whole record of a file cut by a crash.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "pickline/record/recording.hpp"

namespace pickline::record {

namespace {

constexpr std::array<std::uint32_t, 256> makeTable() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = makeTable();

template <typename T>
void put(std::string& out, T value) {
  using U = std::make_unsigned_t<T>;
  auto u = static_cast<U>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<char>((u >> (8 * i)) & 0xFFu));
}

template <typename T>
T get(const char* p) {
  using U = std::make_unsigned_t<T>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) u |= static_cast<U>(static_cast<unsigned char>(p[i])) << (8 * i);
  return static_cast<T>(u);
}

bool knownType(std::uint8_t t) {
  switch (static_cast<RecordType>(t)) {
    case RecordType::Header:
    case RecordType::LinkName:
    case RecordType::Received:
    case RecordType::Sent:
    case RecordType::State:
    case RecordType::Signal:
    case RecordType::Timer:
    case RecordType::Clock:
    case RecordType::Stop:
    case RecordType::End:
      return true;
  }
  return false;
}

}  // namespace

std::uint32_t crc32(std::string_view bytes) noexcept {
  std::uint32_t c = 0xFFFFFFFFu;
  for (char ch : bytes) c = kCrcTable[(c ^ static_cast<unsigned char>(ch)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string encode_record(const Record& r) {
  std::string body;
  body.reserve(kBodyHeaderBytes + r.data.size());
  put<std::uint8_t>(body, static_cast<std::uint8_t>(r.type));
  put<std::uint16_t>(body, r.link);
  put<std::int64_t>(body, r.time_ns);
  put<std::int64_t>(body, r.request_ns);
  put<std::uint64_t>(body, r.sequence);
  put<std::uint8_t>(body, r.value);
  body += r.data;
  std::string frame;
  frame.reserve(body.size() + 8);
  put<std::uint32_t>(frame, static_cast<std::uint32_t>(body.size()));
  frame += body;
  put<std::uint32_t>(frame, crc32(body));
  return frame;
}

// ---- writer ------------------------------------------------------------------------------------

RecordingWriter::~RecordingWriter() { close(); }

bool RecordingWriter::open(const std::filesystem::path& path, std::string* error) {
  std::lock_guard lock(m_mutex);
  if (m_fd >= 0) ::close(m_fd);
  m_fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (m_fd < 0) {
    if (error) *error = std::strerror(errno);
    return false;
  }
  m_buffer.assign(kMagic.data(), kMagic.size());
  m_records = 0;
  m_failed = false;
  return flushLocked();
}

bool RecordingWriter::isOpen() const {
  std::lock_guard lock(m_mutex);
  return m_fd >= 0;
}

void RecordingWriter::append(const Record& record) {
  std::lock_guard lock(m_mutex);
  if (m_fd < 0) return;
  m_buffer += encode_record(record);
  ++m_records;
}

bool RecordingWriter::flush() {
  std::lock_guard lock(m_mutex);
  return flushLocked();
}

bool RecordingWriter::flushLocked() {
  if (m_fd < 0) return false;
  std::size_t done = 0;
  while (done < m_buffer.size()) {
    const ssize_t n = ::write(m_fd, m_buffer.data() + done, m_buffer.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      m_failed = true;
      m_buffer.erase(0, done);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  m_buffer.clear();
  return !m_failed;
}

std::size_t RecordingWriter::pending() const {
  std::lock_guard lock(m_mutex);
  return m_buffer.size();
}

void RecordingWriter::close() {
  std::lock_guard lock(m_mutex);
  if (m_fd < 0) return;
  (void)flushLocked();
  ::close(m_fd);
  m_fd = -1;
}

std::uint64_t RecordingWriter::records() const {
  std::lock_guard lock(m_mutex);
  return m_records;
}

// ---- reader ------------------------------------------------------------------------------------

const Record* Recording::end_record() const {
  for (auto it = records.rbegin(); it != records.rend(); ++it)
    if (it->type == RecordType::End) return &*it;
  return nullptr;
}

std::string Recording::header_json() const {
  for (const Record& r : records)
    if (r.type == RecordType::Header) return r.data;
  return {};
}

std::vector<std::string> Recording::link_names() const {
  std::vector<std::string> names;
  for (const Record& r : records) {
    if (r.type != RecordType::LinkName) continue;
    if (names.size() <= r.link) names.resize(static_cast<std::size_t>(r.link) + 1);
    names[r.link] = r.data;
  }
  return names;
}

ReadStatus read_recording(const std::filesystem::path& path, Recording& out, std::string* error) {
  out = Recording{};
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = "cannot open '" + path.string() + "'";
    return ReadStatus::CannotOpen;
  }
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  out.file_bytes = bytes.size();
  if (bytes.size() < kMagic.size() || std::string_view(bytes.data(), kMagic.size()) != kMagic) {
    if (error) *error = "'" + path.string() + "' is not a Pickline recording (no PLREC001 magic)";
    return ReadStatus::NotARecording;
  }
  std::size_t at = kMagic.size();
  out.valid_bytes = at;
  while (at < bytes.size()) {
    if (bytes.size() - at < 4) {
      out.end = ReadEnd::Torn;
      break;
    }
    const auto n = get<std::uint32_t>(bytes.data() + at);
    if (n < kBodyHeaderBytes || n > kMaxBodyBytes) {
      out.end = ReadEnd::Corrupt;
      break;
    }
    if (bytes.size() - at - 4 < static_cast<std::size_t>(n) + 4) {
      out.end = ReadEnd::Torn;
      break;
    }
    const char* body = bytes.data() + at + 4;
    const auto crc = get<std::uint32_t>(body + n);
    if (crc != crc32(std::string_view(body, n)) || !knownType(static_cast<std::uint8_t>(body[0]))) {
      out.end = ReadEnd::Corrupt;
      break;
    }
    Record r;
    r.type = static_cast<RecordType>(static_cast<std::uint8_t>(body[0]));
    r.link = get<std::uint16_t>(body + 1);
    r.time_ns = get<std::int64_t>(body + 3);
    r.request_ns = get<std::int64_t>(body + 11);
    r.sequence = get<std::uint64_t>(body + 19);
    r.value = static_cast<std::uint8_t>(body[27]);
    r.data.assign(body + kBodyHeaderBytes, n - kBodyHeaderBytes);
    out.records.push_back(std::move(r));
    at += 4 + static_cast<std::size_t>(n) + 4;
    out.valid_bytes = at;
  }
  return ReadStatus::Ok;
}

RecordingCheck check_recording(const std::filesystem::path& path) {
  RecordingCheck c;
  Recording rec;
  std::string error;
  const ReadStatus st = read_recording(path, rec, &error);
  if (st != ReadStatus::Ok) {
    c.message = error;
    return c;
  }
  c.records = rec.records.size();
  c.end = rec.end;
  c.valid_bytes = rec.valid_bytes;
  c.file_bytes = rec.file_bytes;
  std::int64_t first = std::numeric_limits<std::int64_t>::max();
  std::int64_t last = std::numeric_limits<std::int64_t>::min();
  for (const Record& r : rec.records) {
    if (r.type != RecordType::Received && r.type != RecordType::Sent) continue;
    first = std::min(first, r.time_ns);
    last = std::max(last, r.time_ns);
  }
  if (last > first) c.duration_s = static_cast<double>(last - first) * 1e-9;
  c.state = rec.end_record() ? RecordingState::Complete : RecordingState::Orphaned;
  return c;
}

std::vector<std::filesystem::path> find_orphaned_recordings(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(directory, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ".plrec") continue;
    if (check_recording(e.path()).state == RecordingState::Orphaned) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string_view to_string(RecordingState s) noexcept {
  switch (s) {
    case RecordingState::Complete: return "complete";
    case RecordingState::Orphaned: return "orphaned";
    case RecordingState::NotARecording: return "not_a_recording";
  }
  return "?";
}

std::string_view to_string(ReadEnd e) noexcept {
  switch (e) {
    case ReadEnd::Clean: return "clean";
    case ReadEnd::Torn: return "torn";
    case ReadEnd::Corrupt: return "corrupt";
  }
  return "?";
}

}  // namespace pickline::record
