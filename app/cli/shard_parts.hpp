#pragma once
// Deterministic shards of the batch commands (`sweep --shard K/N`, `optimize --shard K/N`) and
// the merge of their part files (`sweep-merge`), docs/sharding.md.
//
// A command's whole output is a preamble (e.g. the CSV header) followed by one line per work item
// in a fixed order. Shard K of N takes the contiguous items [floor((K-1) T / N), floor(K T / N)) of
// the T items and writes a part file:
//   # pickline-part format=1 command=<name> fingerprint=<16 hex> shard=K/N first=<i> rows=<n> total=T preamble=<p>
//   <the p preamble lines, exactly as in the whole output>
//   <its n item lines>
// The fingerprint is FNV-1a 64 of a canonical text of everything the output depends on (program
// version, cell, options, grid), so parts of different runs never mix. merge_parts() checks that
// the parts are one complete set (every shard once, same fingerprint / N / total / preamble, each
// part exactly its shard's rows) and returns preamble + items in order: byte-identical to the
// single run's output.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pickline::cli {

//! Shard K of N (1 <= K <= N <= kMaxShards).
struct ShardSpec {
  std::size_t k{1};  //!< 1-based shard index
  std::size_t n{1};  //!< number of shards
};

//! Most shards of one run.
inline constexpr std::size_t kMaxShards = 10'000;

//! Parses "K/N"; UsageError naming `option` ("--shard") and the accepted form otherwise.
[[nodiscard]] ShardSpec shard_option(std::string_view option, std::string_view text);

//! The items [first, first + count) of shard `s` among `total` items.
struct RowRange {
  std::size_t first{0};  //!< first item index (0-based)
  std::size_t count{0};  //!< items in the shard
};
[[nodiscard]] RowRange shard_rows(const ShardSpec& s, std::size_t total) noexcept;

//! FNV-1a 64 of `canonical`, as 16 lower-case hex digits.
[[nodiscard]] std::string fingerprint(std::string_view canonical);

//! The first line of a part file (with its '\n').
[[nodiscard]] std::string part_line(std::string_view command, std::string_view fingerprint_hex, const ShardSpec& s,
                                    const RowRange& rows, std::size_t total, std::size_t preamble_lines);

//! The whole output (preamble + item lines) of the given part files, checked as described above.
//! UsageError naming the file (and `option` for an empty list) for anything that does not fit.
[[nodiscard]] std::string merge_parts(const std::vector<std::string>& paths);

}  // namespace pickline::cli
