// Encoder registers -> raw count -> continuous count -> belt position and speed.
// Register words are assembled per EncoderRegisters::word_order; the counter is unwrapped by
// taking each step modulo 2^bits into [-2^(bits-1), 2^(bits-1)); the speed is the least-squares
// slope of (t, position) over a sliding window: s = sum((t - tm)(x - xm)) / sum((t - tm)^2).
#include <fmt/format.h>

#include <cmath>

#include "pickline/link/encoder.hpp"

namespace pickline::link {

const char* to_string(RegisterTable table) noexcept {
  return table == RegisterTable::Holding ? "holding" : "input";
}
const char* to_string(WordOrder order) noexcept {
  return order == WordOrder::HighFirst ? "high_first" : "low_first";
}

Validation EncoderRegisters::validate() const {
  if (counter_bits != 16 && counter_bits != 32)
    return Validation::invalid("counter_bits",
                               fmt::format("counter_bits must be 16 or 32, got {}", counter_bits));
  const int last = 65535 - (register_count() - 1);
  if (address < 0 || address > last)
    return Validation::invalid(
        "address",
        fmt::format("address must be in [0, {}] for a {}-bit counter, got {}", last, counter_bits, address));
  if (unit_id < 0 || unit_id > 247)
    return Validation::invalid("unit_id", fmt::format("unit_id must be in [0, 247], got {}", unit_id));
  return Validation::valid();
}

std::uint32_t combine_registers(std::span<const std::uint16_t> registers,
                                const EncoderRegisters& layout) noexcept {
  if (layout.counter_bits == 16) return registers.empty() ? 0u : registers[0];
  if (registers.size() < 2) return registers.empty() ? 0u : registers[0];
  const std::uint32_t first = registers[0];
  const std::uint32_t second = registers[1];
  return layout.word_order == WordOrder::HighFirst ? (first << 16) | second : (second << 16) | first;
}

std::array<std::uint16_t, 2> split_count(std::uint32_t count, const EncoderRegisters& layout) noexcept {
  if (layout.counter_bits == 16) return {static_cast<std::uint16_t>(count & 0xFFFFu), 0};
  const auto hi = static_cast<std::uint16_t>(count >> 16);
  const auto lo = static_cast<std::uint16_t>(count & 0xFFFFu);
  return layout.word_order == WordOrder::HighFirst ? std::array<std::uint16_t, 2>{hi, lo}
                                                   : std::array<std::uint16_t, 2>{lo, hi};
}

Validation EncoderScale::validate() const {
  if (!std::isfinite(counts_per_mm) || std::abs(counts_per_mm) < 1e-6 || std::abs(counts_per_mm) > 1e9)
    return Validation::invalid(
        "counts_per_mm",
        fmt::format("counts_per_mm must be finite with |value| in [1e-06, 1e+09] counts/mm, got {}",
                    counts_per_mm));
  return Validation::valid();
}

CounterUnwrapper::CounterUnwrapper(int counter_bits) noexcept
    : modulus_(counter_bits == 16 ? (1ULL << 16) : (1ULL << 32)),
      mask_(counter_bits == 16 ? 0xFFFFu : 0xFFFFFFFFu) {}

void CounterUnwrapper::reset() noexcept {
  started_ = false;
  last_raw_ = 0;
  value_ = 0;
  wraps_ = 0;
}

std::int64_t CounterUnwrapper::update(std::uint32_t raw) noexcept {
  raw &= mask_;
  if (!started_) {
    started_ = true;
    last_raw_ = raw;
    value_ = static_cast<std::int64_t>(raw);
    return value_;
  }
  // Step modulo 2^bits, mapped into [-2^(bits-1), 2^(bits-1)).
  std::uint64_t step = (static_cast<std::uint64_t>(raw) + modulus_ - last_raw_) % modulus_;
  std::int64_t signed_step = static_cast<std::int64_t>(step);
  if (step >= modulus_ / 2) signed_step -= static_cast<std::int64_t>(modulus_);
  // A wrap happened when the raw value moved the other way than the step.
  if ((signed_step > 0 && raw < last_raw_) || (signed_step < 0 && raw > last_raw_)) ++wraps_;
  value_ += signed_step;
  last_raw_ = raw;
  return value_;
}

std::int64_t CounterUnwrapper::unwrap_near(std::uint32_t raw, std::int64_t reference) const noexcept {
  raw &= mask_;
  const auto m = static_cast<std::int64_t>(modulus_);
  const std::int64_t ref_mod = ((reference % m) + m) % m;
  std::int64_t step = static_cast<std::int64_t>(raw) - ref_mod;
  if (step >= m / 2) step -= m;
  if (step < -m / 2) step += m;
  return reference + step;
}

Validation SpeedEstimatorConfig::validate() const {
  if (!std::isfinite(window) || window <= 0.0 || window > 60.0)
    return Validation::invalid("window", fmt::format("window must be in (0, 60] s, got {}", window));
  if (max_samples < 2 || max_samples > 4096)
    return Validation::invalid("max_samples",
                               fmt::format("max_samples must be in [2, 4096], got {}", max_samples));
  return Validation::valid();
}

BeltSpeedEstimator::BeltSpeedEstimator(SpeedEstimatorConfig config) : config_(config) {
  if (!config_.validate().ok()) config_ = SpeedEstimatorConfig{};
  ring_.resize(config_.max_samples);
}

void BeltSpeedEstimator::reset() noexcept {
  head_ = 0;
  count_ = 0;
  speed_ = 0.0;
  ready_ = false;
}

double BeltSpeedEstimator::latest_time() const noexcept {
  return count_ == 0 ? 0.0 : ring_[(head_ + count_ - 1) % ring_.size()][0];
}

void BeltSpeedEstimator::evict() noexcept {
  const double newest = latest_time();
  while (count_ > 2 && newest - ring_[head_][0] > config_.window) {
    head_ = (head_ + 1) % ring_.size();
    --count_;
  }
}

bool BeltSpeedEstimator::add(double time, double position) noexcept {
  if (!std::isfinite(time) || !std::isfinite(position)) return false;
  if (count_ > 0 && !(time > latest_time())) return false;
  if (count_ == ring_.size()) {
    head_ = (head_ + 1) % ring_.size();
    --count_;
  }
  ring_[(head_ + count_) % ring_.size()] = {time, position};
  ++count_;
  evict();
  // Least squares about the means (times relative to the newest sample against cancellation).
  const double t0 = time;
  double tm = 0.0;
  double xm = 0.0;
  for (std::size_t i = 0; i < count_; ++i) {
    const auto& s = ring_[(head_ + i) % ring_.size()];
    tm += s[0] - t0;
    xm += s[1] - position;
  }
  tm /= static_cast<double>(count_);
  xm /= static_cast<double>(count_);
  double stt = 0.0;
  double stx = 0.0;
  for (std::size_t i = 0; i < count_; ++i) {
    const auto& s = ring_[(head_ + i) % ring_.size()];
    const double dt = (s[0] - t0) - tm;
    stt += dt * dt;
    stx += dt * ((s[1] - position) - xm);
  }
  ready_ = count_ >= 2 && stt > 0.0;
  speed_ = ready_ ? stx / stt : 0.0;
  return true;
}

bool BeltSpeedEstimator::ready() const noexcept { return ready_; }
double BeltSpeedEstimator::speed() const noexcept { return speed_; }

double BeltSpeedEstimator::position_at(double time) const noexcept {
  if (count_ == 0) return 0.0;
  const auto& newest = ring_[(head_ + count_ - 1) % ring_.size()];
  return newest[1] + speed_ * (time - newest[0]);
}

}  // namespace pickline::link
