#pragma once
//! \file Types shared by the protocol codecs of pickline::link: the result of a stream decoder
//! (messages plus the faults met on the way), its counters, and a parse result that carries a
//! reason. The codecs are pure: bytes in, typed messages out and back; no sockets, no clocks.
//! Every stream decoder keeps at most a bounded tail of unconsumed bytes: oversized or garbage
//! input produces a StreamFault and the decoder resynchronises on the next frame boundary.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace pickline::link {

//! Byte order of multi-byte binary fields.
enum class ByteOrder {
  Little,  //!< least significant byte first (what the Dobot clients decode; the default)
  Big,     //!< most significant byte first
};

//! Why a stream decoder dropped bytes.
enum class FaultKind {
  Oversized,  //!< a frame grew beyond the decoder's maximum size; dropped up to the next boundary
  Malformed,  //!< a complete frame did not parse; dropped as a whole
  Resync,     //!< bytes between frames that start no valid frame (binary streams); skipped
};

//! "oversized", "malformed", "resync".
[[nodiscard]] const char* to_string(FaultKind kind) noexcept;

//! One fault met by a stream decoder. The decoder continues after it.
struct StreamFault {
  FaultKind kind{FaultKind::Malformed};  //!< what went wrong
  std::size_t dropped{0};                //!< bytes discarded because of it [bytes]
  std::string reason;                    //!< sentence naming the problem (field, value, limit)
  std::string excerpt;                   //!< first bytes of the dropped data (at most 64, printable)
  bool operator==(const StreamFault&) const = default;
};

//! Output of one feed() call: the messages completed by the new bytes and the faults, in order
//! of appearance within each list. Appended to, never cleared by the decoder.
template <class T>
struct DecodeBatch {
  std::vector<T> messages;          //!< completed messages
  std::vector<StreamFault> faults;  //!< faults
  void clear() {
    messages.clear();
    faults.clear();
  }
};

//! Running counters of a stream decoder since construction or reset().
struct StreamStats {
  std::uint64_t bytes{0};          //!< bytes fed [bytes]
  std::uint64_t messages{0};       //!< messages decoded
  std::uint64_t faults{0};         //!< faults reported
  std::uint64_t dropped_bytes{0};  //!< bytes discarded by faults [bytes]
  bool operator==(const StreamStats&) const = default;
};

//! A parse result: a value, or the reason there is none.
template <class T>
struct Parsed {
  std::optional<T> value;  //!< the value when parsing succeeded
  std::string error;       //!< why it failed (empty on success)

  [[nodiscard]] bool ok() const noexcept { return value.has_value(); }
  [[nodiscard]] static Parsed success(T v) { return Parsed{std::move(v), {}}; }
  [[nodiscard]] static Parsed failure(std::string why) { return Parsed{std::nullopt, std::move(why)}; }
};

//! At most `max` bytes of `bytes` with every non-printable byte written as \xHH (for excerpts).
[[nodiscard]] std::string printable_excerpt(std::string_view bytes, std::size_t max = 64);

}  // namespace pickline::link
