#pragma once
//! \file The conveyor encoder as a PLC exposes it over Modbus: a 32-bit (or 16-bit) count in
//! holding or input registers, turned into belt position [mm] and belt speed [mm/s]. Pure
//! helpers: the Modbus TCP transport is Qt SerialBus in app/link.
//!
//! Register layout: Modbus registers are 16-bit and big-endian on the wire (Modbus application
//! protocol); the order of the two words of a 32-bit value is not standardised, so it is a
//! setting (default: high word first, the common "ABCD" order). The counter wraps at 2^bits;
//! CounterUnwrapper turns the wrapped counts into one continuous 64-bit count as long as the
//! counter moves less than half its range between two reads. Belt speed: least-squares slope
//! of position over the samples of a sliding time window (docs/link-protocols.md, "Encoder").

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "pickline/common/validation.hpp"

namespace pickline::link {

//! Which Modbus table holds the count.
enum class RegisterTable {
  Holding,  //!< holding registers (function 3)
  Input,    //!< input registers (function 4)
};
//! "holding" or "input".
[[nodiscard]] const char* to_string(RegisterTable table) noexcept;

//! Order of the two 16-bit words of a 32-bit count.
enum class WordOrder {
  HighFirst,  //!< register `address` holds bits 31..16 (default)
  LowFirst,   //!< register `address` holds bits 15..0
};
//! "high_first" or "low_first".
[[nodiscard]] const char* to_string(WordOrder order) noexcept;

//! Where and how the PLC exposes the count.
struct EncoderRegisters {
  RegisterTable table{RegisterTable::Holding};  //!< holding or input registers
  int address{0};                               //!< first register (0-based PDU address), in [0, 65534]
  int counter_bits{32};                         //!< counter width [bits], 16 or 32
  WordOrder word_order{WordOrder::HighFirst};   //!< for 32-bit counts
  int unit_id{1};                               //!< Modbus unit (server) id, in [0, 247]

  //! Registers to read: 1 (16-bit) or 2 (32-bit).
  [[nodiscard]] int register_count() const noexcept { return counter_bits == 16 ? 1 : 2; }
  [[nodiscard]] Validation validate() const;
  bool operator==(const EncoderRegisters&) const = default;
};

//! The raw counter value from the registers read (exactly register_count() values).
[[nodiscard]] std::uint32_t combine_registers(std::span<const std::uint16_t> registers,
                                              const EncoderRegisters& layout) noexcept;
//! Server side: the register values holding `count` (its low counter_bits bits); one or two used.
[[nodiscard]] std::array<std::uint16_t, 2> split_count(std::uint32_t count,
                                                       const EncoderRegisters& layout) noexcept;

//! Counts -> millimetres.
struct EncoderScale {
  double counts_per_mm{
      100.0};  //!< encoder counts per mm of belt travel; the sign sets the direction; |.| in [1e-6, 1e9]
  [[nodiscard]] Validation validate() const;
  [[nodiscard]] double to_mm(std::int64_t counts) const noexcept {
    return static_cast<double>(counts) / counts_per_mm;
  }
  bool operator==(const EncoderScale&) const = default;
};

//! Turns a wrapping counter into a continuous count.
class CounterUnwrapper {
 public:
  //! `counter_bits` 16 or 32 (other values are treated as 32).
  explicit CounterUnwrapper(int counter_bits = 32) noexcept;
  //! The continuous count for the next raw reading. The first reading starts at its raw value.
  //! Steps are taken modulo 2^bits into [-2^(bits-1), 2^(bits-1)).
  std::int64_t update(std::uint32_t raw) noexcept;
  //! The continuous count of a raw value taken near the continuous count `reference` (a count
  //! latched by the camera a little earlier or later than the last reading).
  [[nodiscard]] std::int64_t unwrap_near(std::uint32_t raw, std::int64_t reference) const noexcept;
  [[nodiscard]] bool started() const noexcept { return started_; }
  [[nodiscard]] std::int64_t value() const noexcept { return value_; }
  //! Wrap-arounds seen (either direction).
  [[nodiscard]] std::uint64_t wraps() const noexcept { return wraps_; }
  void reset() noexcept;

 private:
  std::uint64_t modulus_;
  std::uint32_t mask_;
  bool started_{false};
  std::uint32_t last_raw_{0};
  std::int64_t value_{0};
  std::uint64_t wraps_{0};
};

//! Settings of the belt speed estimate.
struct SpeedEstimatorConfig {
  double window{0.25};          //!< time span of the samples used [s], in (0, 60]
  std::size_t max_samples{64};  //!< samples kept at most, in [2, 4096]
  [[nodiscard]] Validation validate() const;
  bool operator==(const SpeedEstimatorConfig&) const = default;
};

//! Belt speed from (time, position) samples: the least-squares slope over the samples not older
//! than `window` before the newest one. Exact for a belt at constant speed; with quantised counts
//! the error falls with the window length. Times come from the caller (no clock here).
class BeltSpeedEstimator {
 public:
  explicit BeltSpeedEstimator(SpeedEstimatorConfig config = {});
  //! Adds a sample; a time not after the newest sample's replaces nothing and is ignored.
  //! Returns false when ignored.
  bool add(double time, double position) noexcept;
  //! True once two samples with different times are in the window.
  [[nodiscard]] bool ready() const noexcept;
  //! The slope [mm/s]; 0 until ready().
  [[nodiscard]] double speed() const noexcept;
  //! The position extrapolated to `time` from the newest sample with speed() [mm].
  [[nodiscard]] double position_at(double time) const noexcept;
  //! Samples in the window.
  [[nodiscard]] std::size_t samples() const noexcept { return count_; }
  //! Newest sample time [s] (0 when empty).
  [[nodiscard]] double latest_time() const noexcept;
  void reset() noexcept;

 private:
  void evict() noexcept;
  SpeedEstimatorConfig config_;
  std::vector<std::array<double, 2>> ring_;
  std::size_t head_{0};  // index of the oldest sample
  std::size_t count_{0};
  double speed_{0.0};
  bool ready_{false};
};

}  // namespace pickline::link
