#pragma once
// Every work and memory bound of pickline-cli in one place (README "CLI contract", "Limits").
// Each command checks its bounds before doing the work and refuses, naming the option, what
// would exceed them (exit 2). The figures keep the worst accepted run within minutes and a few
// hundred MB on the 2-core reference machine (docs/cli.md, "Limits", has the reasons).
#include <cstddef>
#include <cstdint>

namespace pickline::cli::limits {

//! Largest CSV file read by --in [bytes] (64 MiB).
inline constexpr std::size_t kMaxInputBytes = 64u << 20;
//! Largest layout file read by `compare --layout` [bytes] (1 MiB; a JSON document takes ~10x
//! its size in memory once parsed, and 10,000 cases fit in a few kB).
inline constexpr std::size_t kMaxLayoutBytes = 1u << 20;
//! Most data rows of a --in CSV file.
inline constexpr std::size_t kMaxCsvRows = 1'000'000;
//! Most columns of a --in CSV file.
inline constexpr std::size_t kMaxCsvColumns = 1'000;
//! Most rows of `profile --samples` (duration / --ts + 2).
inline constexpr std::size_t kMaxProfileSamples = 1'000'000;
//! Most workpieces of one `simulate` run (--count).
inline constexpr std::uint64_t kMaxSimulateCount = 1'000'000;
//! Most workpieces of one `simulate-vision` run (--count); every one is rendered and detected.
inline constexpr std::uint64_t kMaxSimulateVisionCount = 10'000;
//! Most camera frames one `simulate-vision` run renders and detects (~3 ms of CPU each: ~5 min).
inline constexpr std::uint64_t kMaxSimulateVisionFrames = 100'000;
//! Most rows `simulate --trace` writes (about 100 bytes each: ~0.5 GB, streamed, never held).
inline constexpr std::size_t kMaxTraceRows = 5'000'000;
//! Most workpieces per set of `simulate --table4` (10 runs: 5 sets x 2 methods).
inline constexpr std::uint64_t kMaxTable4Count = 100'000;
//! Most values in one `sweep` list (--F, --amax, --jmax, --vc).
inline constexpr std::size_t kMaxSweepListValues = 1'000;
//! Most grid points of one `sweep`.
inline constexpr std::uint64_t kMaxSweepPoints = 10'000;
//! Most workpieces simulated by one `sweep` (grid points x --count).
inline constexpr std::uint64_t kMaxSweepWorkpieces = 2'000'000;
//! Most worker threads of `sweep` (--threads).
inline constexpr std::uint64_t kMaxSweepThreads = 256;
//! Most workpieces per simulation of `optimize` (--count; it runs thousands of simulations).
inline constexpr std::uint64_t kMaxOptimizeCount = 100'000;
//! Most simulations one `optimize` run may be allowed (--max-evaluations).
inline constexpr std::uint64_t kMaxOptimizeEvaluations = 1'000'000;
//! Default cap on the simulations of one `optimize` run (--max-evaluations): about 5 minutes of
//! one core with 300 workpieces per simulation on the reference machine.
inline constexpr std::uint64_t kDefaultOptimizeEvaluations = 12'000;
//! Most timing repetitions per case of `compare` (--repeats).
inline constexpr std::uint64_t kMaxCompareRepeats = 1'000;
//! Most cases of a comparison layout (sets x place points x workpieces).
inline constexpr std::uint64_t kMaxCompareCases = 10'000;
//! Most timed predictions of one `compare` run (cases x --repeats, per method).
inline constexpr std::uint64_t kMaxComparePredictions = 1'000'000;
//! Most workpieces per burst of the burst stream (--burst-size).
inline constexpr std::uint64_t kMaxBurstSize = 1'000;

}  // namespace pickline::cli::limits
