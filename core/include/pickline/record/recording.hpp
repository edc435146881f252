#pragma once
//! \file The recording file of `pickline-cli run --record` (docs/recording.md): every link's
//! traffic with its time stamps, plus what a deterministic replay needs (the run's settings, the
//! link states, the loop's timers and clock reads), in framed records with a CRC-32 each, so a
//! file cut anywhere (kill -9, power loss) is read up to its last whole record, and a recording
//! without its End record is recognised as orphaned by a crash.
//!
//! Frame: u32 body length (little-endian) | body | u32 CRC-32 (IEEE 802.3) of the body.
//! Body: u8 type | u16 link | i64 time_ns | i64 request_ns | u64 sequence | u8 value | data.
//! The file starts with the 8 bytes "PLREC001". Plain C++ (no Qt), usable by any tool.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pickline::record {

//! The first 8 bytes of every recording (format version 1).
inline constexpr std::string_view kMagic{"PLREC001", 8};
//! Bytes of a body before its data.
inline constexpr std::size_t kBodyHeaderBytes = 28;
//! Largest body a reader accepts [bytes] (a length above it is corruption, not a record).
inline constexpr std::uint32_t kMaxBodyBytes = 64u << 20;

//! What a record holds (docs/recording.md, "Record types").
enum class RecordType : std::uint8_t {
  Header = 'H',    //!< data: JSON (format, start instants, the run's settings)
  LinkName = 'N',  //!< link: index; data: the link's name (before any other record of it)
  Received = 'R',  //!< bytes a link read: time = receipt [ns], request = poll request [ns], sequence, data
  Sent = 'S',      //!< bytes a link wrote: time [ns], data
  State = 'C',     //!< a link's state changed: value = LinkState (0 disconnected .. 4 failed), time [ns]
  Signal = 'c',    //!< the loop saw a link's connected (value 1) / disconnected (value 0) signal
  Timer = 'T',     //!< one of the loop's timers fired: value = timer id, time [ns]
  Clock = 'K',     //!< one read of the monotonic clock by the loop's thread: time = the value [ns]
  Stop = 'G',      //!< the loop saw a stop request (SIGINT/SIGTERM): value = signal number
  End = 'E',       //!< the run ended: value = exit code; data: the summary JSON it printed
};

//! One record.
struct Record {
  RecordType type{RecordType::Clock};  //!< kind
  std::uint16_t link{0};               //!< link index (LinkName, Received, Sent, State, Signal)
  std::int64_t time_ns{0};             //!< monotonic clock [ns]
  std::int64_t request_ns{0};          //!< Received on a request/reply link: when the request left [ns]; else 0
  std::uint64_t sequence{0};           //!< Received: chunk number on its link
  std::uint8_t value{0};               //!< State, Signal, Timer, Stop, End: see RecordType
  std::string data;                    //!< bytes (Received, Sent), text (Header, LinkName, End)
  bool operator==(const Record&) const = default;
};

//! CRC-32 (IEEE 802.3, reflected, init and final xor 0xFFFFFFFF) of `bytes`.
[[nodiscard]] std::uint32_t crc32(std::string_view bytes) noexcept;

//! The frame of `record` (length, body, CRC).
[[nodiscard]] std::string encode_record(const Record& record);

//! Appends records to a recording. Thread-safe. Records are buffered and written (write(2))
//! by flush(); what flush() wrote survives a kill of the process. Nothing is ever rewritten.
class RecordingWriter {
 public:
  RecordingWriter() = default;
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;
  ~RecordingWriter();

  //! Creates (truncates) `path` and writes the magic. False with `error` set when it cannot.
  [[nodiscard]] bool open(const std::filesystem::path& path, std::string* error = nullptr);
  [[nodiscard]] bool isOpen() const;
  //! Buffers one record.
  void append(const Record& record);
  //! Writes the buffer to the file. False when a write failed (disk full, ...).
  bool flush();
  //! Bytes buffered and not yet written.
  [[nodiscard]] std::size_t pending() const;
  //! Flushes and closes.
  void close();
  //! Records appended since open().
  [[nodiscard]] std::uint64_t records() const;

 private:
  bool flushLocked();
  mutable std::mutex m_mutex;
  int m_fd{-1};
  std::string m_buffer;
  std::uint64_t m_records{0};
  bool m_failed{false};
};

//! Why reading stopped.
enum class ReadEnd {
  Clean,  //!< the file ends after a whole record
  Torn,   //!< the last frame is incomplete (the writer was killed in the middle of a write)
  Corrupt,  //!< a frame's CRC or length is wrong (the rest of the file is not trusted)
};

//! A whole recording in memory: every valid record in file order.
struct Recording {
  std::vector<Record> records;     //!< the valid records
  ReadEnd end{ReadEnd::Clean};     //!< how the file ended
  std::uint64_t valid_bytes{0};    //!< bytes up to the end of the last valid record
  std::uint64_t file_bytes{0};     //!< size of the file
  //! The End record, if the run finished.
  [[nodiscard]] const Record* end_record() const;
  //! The Header record's JSON text ("" without one).
  [[nodiscard]] std::string header_json() const;
  //! Link names by index (from the LinkName records).
  [[nodiscard]] std::vector<std::string> link_names() const;
};

//! Result of reading a recording.
enum class ReadStatus {
  Ok,             //!< read (see Recording::end for how it ended)
  CannotOpen,     //!< no such file, or not readable
  NotARecording,  //!< the file does not start with kMagic
};

//! Reads `path` completely. `out` holds the valid records also when the tail is torn or corrupt.
[[nodiscard]] ReadStatus read_recording(const std::filesystem::path& path, Recording& out,
                                        std::string* error = nullptr);

//! What state a recording is in.
enum class RecordingState {
  Complete,       //!< ends with an End record
  Orphaned,       //!< valid records but no End record: the writing process died (or still runs)
  NotARecording,  //!< missing, unreadable, or not a recording
};

//! The state of a recording file and what it holds.
struct RecordingCheck {
  RecordingState state{RecordingState::NotARecording};  //!< complete / orphaned / not a recording
  std::size_t records{0};          //!< valid records
  ReadEnd end{ReadEnd::Clean};     //!< how the file ended
  std::uint64_t valid_bytes{0};    //!< [bytes]
  std::uint64_t file_bytes{0};     //!< [bytes]
  double duration_s{0.0};          //!< last minus first time stamp of the traffic records [s]
  std::string message;             //!< why NotARecording
};

//! Checks one recording: an orphaned recording (no End record) is one a crash left behind.
[[nodiscard]] RecordingCheck check_recording(const std::filesystem::path& path);

//! Every orphaned recording (`*.plrec`) in `directory` (not recursive), sorted by path: the
//! ones a GUI offers back at its next start.
[[nodiscard]] std::vector<std::filesystem::path> find_orphaned_recordings(const std::filesystem::path& directory);

//! "complete", "orphaned", "not_a_recording".
[[nodiscard]] std::string_view to_string(RecordingState state) noexcept;
//! "clean", "torn", "corrupt".
[[nodiscard]] std::string_view to_string(ReadEnd end) noexcept;

}  // namespace pickline::record
