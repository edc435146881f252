// `pickline-cli fit` (docs/limit-fit.md, docs/cli.md) on recordings written here: real .plrec
// files (core RecordingWriter) whose Dobot feedback packets (core encode_feedback, 8 ms integer
// time stamps) carry level moves integrated from a reference S-curve (tests/support) of known
// limits. The moves are short enough that F is never reached: the fit must say so, keep the
// cell's F in --write-cell and recover a_max and J_max.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <random>

#include "cli_runner.hpp"
#include "pickline/link/dobot_feedback.hpp"
#include "pickline/record/recording.hpp"
#include "property_env.hpp"
#include "reference_scurve.hpp"

namespace pickline {
namespace {

using nlohmann::json;
using testing::run_cli;

// F = 300 is not reached by 20..100 mm moves (R3 = F (a/J + F/a) = 136.5 mm); a_max is (R2 = 10.2 mm).
const testing::Law kLaw{300.0, 800.0, 10000.0};

std::string writeRecording(const std::string& name, int moves, bool withFeedback) {
  const std::string path = (testing::temp_dir() / name).string();
  record::RecordingWriter w;
  EXPECT_TRUE(w.open(path));
  w.append({record::RecordType::LinkName, 0, 0, 0, 0, 0, withFeedback ? "dobot.feedback" : "dobot.dashboard"});
  std::mt19937_64 rng(testing::property_seed());
  std::uniform_real_distribution<double> len(20.0, 100.0);
  // Timeline: rest 0.2 s, move, rest 0.2 s, ... along x and back (alternating sign).
  struct Piece {
    double t0, L, sign, x0;
    std::array<double, 7> d;
  };
  std::vector<Piece> pieces;
  double t = 0.2, x = 0.0;
  for (int i = 0; i < moves; ++i) {
    const double L = len(rng), sign = i % 2 ? -1.0 : 1.0;
    const auto d = testing::durations(L, kLaw);
    pieces.push_back({t, L, sign, x, d});
    x += sign * L;
    t += testing::total(d) + 0.2;
  }
  std::size_t k = 0;
  for (std::uint64_t ms = 0; ms <= static_cast<std::uint64_t>(t * 1000.0) + 200; ms += 8) {
    const double ts = static_cast<double>(ms) / 1000.0;
    while (k + 1 < pieces.size() && ts >= pieces[k + 1].t0) ++k;
    double px = pieces.empty() ? 0.0 : pieces[k].x0;
    if (!pieces.empty() && ts >= pieces[k].t0) {
      const Piece& p = pieces[k];
      const double s = ts - p.t0 >= testing::total(p.d) ? p.L : testing::position(p.d, kLaw, ts - p.t0);
      px += p.sign * s;
    }
    link::FeedbackPacket packet;
    packet.time_stamp = ms;
    packet.tool_vector_actual = {px + 200.0, -150.0, -40.0, 0.0, 0.0, 0.0};
    packet.speed_scaling = 1.0;
    w.append({record::RecordType::Received, 0, static_cast<std::int64_t>(ms) * 1000000, 0, ms / 8, 0,
              link::encode_feedback(packet)});
  }
  w.close();
  return path;
}

TEST(CliFit, ShortMovesFitAccelerationAndJerkAndLeaveFUnclaimed) {
  const std::string rec = writeRecording("short.plrec", 12, true);
  const std::string out = (testing::temp_dir() / "fitted.json").string();
  const auto r = run_cli("fit '" + rec + "' --write-cell '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  const json& f = j.at("level").at("fit");
  EXPECT_EQ(f.at("status"), "ok");
  EXPECT_EQ(f.at("moves_used"), 12);
  EXPECT_EQ(f.at("max_velocity").at("identifiability"), "not_reached");
  EXPECT_FALSE(f.at("max_velocity").contains("value"));
  EXPECT_LT(f.at("max_velocity").at("lower_bound").get<double>(), kLaw.F);
  EXPECT_NEAR(f.at("max_acceleration").at("value").get<double>() / kLaw.a, 1.0, 0.005);
  EXPECT_NEAR(f.at("max_jerk").at("value").get<double>() / kLaw.J, 1.0, 0.005);
  EXPECT_EQ(j.at("cell"), "default");
  EXPECT_EQ(j.at("level").at("moves").size(), 12u);
  EXPECT_EQ(r.err, "warning: fit: /motion/max_velocity was not reached by any move: the cell's 450 is kept\n");
  const json cell = json::parse(testing::read_file(out));
  EXPECT_EQ(cell.at("motion").at("max_velocity").get<double>(), 450.0);  // the cell's, not a guess
  EXPECT_EQ(cell.at("motion").at("max_acceleration").get<double>(), f.at("max_acceleration").at("value").get<double>());
  EXPECT_EQ(cell.at("motion").at("max_jerk").get<double>(), f.at("max_jerk").at("value").get<double>());
  // Planned (the default cell: 450, 1000, 15000) is faster than these moves: every difference > 0.
  for (const json& m : j.at("level").at("moves")) EXPECT_GT(m.at("duration_difference_s").get<double>(), 0.0);
}

TEST(CliFit, TooFewMovesIsAFailureWithTheReason) {
  const std::string rec = writeRecording("two.plrec", 2, true);
  const auto r = run_cli("fit '" + rec + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err,
            "error: fit: level moves: moves: at least 3 moves the controller did not slow down are needed to fit "
            "limits, got 2 (0 slowed ones left out)\n");
  const json j = json::parse(r.out);  // the report is printed all the same
  EXPECT_EQ(j.at("level").at("fit").at("status"), "too_few_moves");
  EXPECT_EQ(j.at("level").at("moves").size(), 2u);
  const auto w = run_cli("fit '" + rec + "' --write-cell '" + (testing::temp_dir() / "never.json").string() + "'");
  EXPECT_EQ(w.status, 1);
  EXPECT_FALSE(std::filesystem::exists(testing::temp_dir() / "never.json"));
}

TEST(CliFit, RecordingWithoutFeedbackAndFilesThatAreNoRecordings) {
  const std::string rec = writeRecording("nofeedback.plrec", 4, false);
  auto r = run_cli("fit '" + rec + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "error: fit: '" + rec + "' holds no Dobot feedback (no link named dobot.feedback)\n");
  r = run_cli("fit /nonexistent/x.plrec");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: fit: ", 0), 0u) << r.err;
  const auto text = testing::temp_dir() / "text.plrec";
  testing::write_file(text, "hello");
  r = run_cli("fit '" + text.string() + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: fit: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

TEST(CliFit, BadOptionValuesAreUsageErrorsNamingTheOption) {
  const std::string rec = writeRecording("opts.plrec", 4, true);
  for (const std::string v : {"", " ", "nan", "inf", "-1", "1e400", "0x10", "010", "5abc", "101", "1e-320"}) {
    const auto r = run_cli("fit '" + rec + "' --rest-tolerance='" + v + "'");
    EXPECT_EQ(r.status, 2) << v << ": " << r.err;
    EXPECT_EQ(r.err.rfind("error: --rest-tolerance", 0), 0u) << v << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.out, "");
  }
  for (const std::string v : {"0", "-1", "1.5", "1e3", "", "1000001", "07"}) {
    const auto r = run_cli("fit '" + rec + "' --min-moves='" + v + "'");
    EXPECT_EQ(r.status, 2) << v << ": " << r.err;
    EXPECT_EQ(r.err.rfind("error: --min-moves", 0), 0u) << v << ": " << r.err;
  }
  const auto r = run_cli("fit '" + rec + "' --write-cell ''");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error: --write-cell", 0), 0u) << r.err;
}

}  // namespace
}  // namespace pickline
