// `pickline-cli simulate` on the steppable simulation (issue 8, section 2), on the real binary:
// the JSON and the event log equal those of the batch simulation before the change (golden files
// first written by main at 9626837, rewritten by levelmove, tests/data/sim_golden), and the robot
// trace of --trace is physical:
// TCP = forward kinematics of its joints, the tool on the workpiece at the pick instant (computed
// here from the arrival time, the belt speed and direction), phases in the documented order,
// joint velocities within the limits. Bad --trace options are refused up front.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_expect.hpp"
#include "cli_runner.hpp"

namespace pickline {
namespace {

using testing::csv_rows;
using testing::read_file;
using testing::expect_usage_error;
using testing::run_cli;
using testing::temp_dir;
using testing::write_file;

const std::string kGolden = std::string(PICKLINE_TEST_DATA_DIR) + "/sim_golden";

struct GoldenCase {
  std::string name;
  std::string args;
};

std::vector<GoldenCase> golden_cases() {
  std::vector<GoldenCase> out;
  std::ifstream in(kGolden + "/cases.txt");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const auto sp = line.find(' ');
    std::string args = line.substr(sp + 1);
    for (std::size_t p; (p = args.find("@CELLS@")) != std::string::npos;) args.replace(p, 7, kGolden + "/cells");
    out.push_back({line.substr(0, sp), args});
  }
  return out;
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return std::nullopt;
  return v;
}

std::map<std::string, std::size_t> columns(const std::vector<std::string>& header) {
  std::map<std::string, std::size_t> out;
  for (std::size_t i = 0; i < header.size(); ++i) out[header[i]] = i;
  return out;
}

TEST(CliSimulateGolden, JsonAndEventsEqualTheBatchSimulationOfMain) {
  const auto cases = golden_cases();
  ASSERT_EQ(cases.size(), 12u) << "missing " << kGolden << "/cases.txt";
  for (const auto& c : cases) {
    const auto events = temp_dir() / (c.name + ".events.csv");
    const auto r = run_cli("simulate " + c.args + " --events '" + events.string() + "'");
    ASSERT_EQ(r.status, 0) << c.name << ": " << r.err;
    const auto expected = nlohmann::json::parse(read_file(kGolden + "/" + c.name + ".json"));
    const auto got = nlohmann::json::parse(r.out);
    EXPECT_EQ(got, expected) << c.name << "\n" << got.dump(2);
    // The event log: every column of the old log, same rows (the old file has 9 significant
    // digits, the new one round-trip precision).
    const auto old_rows = csv_rows(read_file(kGolden + "/" + c.name + ".events.csv"));
    const auto new_rows = csv_rows(read_file(events));
    ASSERT_EQ(new_rows.size(), old_rows.size()) << c.name;
    const auto cols = columns(new_rows[0]);
    for (std::size_t j = 0; j < old_rows[0].size(); ++j) {
      ASSERT_TRUE(cols.count(old_rows[0][j])) << c.name << ": column " << old_rows[0][j];
      const std::size_t k = cols.at(old_rows[0][j]);
      for (std::size_t i = 1; i < old_rows.size(); ++i) {
        const std::string& a = old_rows[i][j];
        const std::string& b = new_rows[i][k];
        const auto na = number(a);
        const auto nb = number(b);
        if (na && nb) {
          ASSERT_LE(std::abs(*na - *nb), 1e-8 * std::max(std::abs(*na), std::abs(*nb)) + 1e-12)
              << c.name << " row " << i << " " << old_rows[0][j] << ": " << a << " vs " << b;
        } else {
          ASSERT_EQ(a, b) << c.name << " row " << i << " " << old_rows[0][j];
        }
      }
    }
  }
}

// The robot of a cell JSON file, read here (not through the core).
struct Arm {
  double bx, by, bz, yaw, a1, a2;
  std::array<double, 4> vmax;
  std::array<std::pair<double, double>, 4> limits;
};

Arm arm_of(const nlohmann::json& cell) {
  const auto& r = cell["robot"];
  Arm a{r["base"]["x"], r["base"]["y"], r["base"]["z"], r["base"]["yaw"], r["link_lengths"][0], r["link_lengths"][1],
        {}, {}};
  for (int j = 0; j < 4; ++j) {
    a.vmax[j] = r["joint_max_velocity"][j];
    a.limits[j] = {r["joint_limits"][j]["min"], r["joint_limits"][j]["max"]};
  }
  return a;
}

struct TraceRow {
  double t, x, y, z;
  std::array<double, 4> q;
  std::string state;
  std::string piece;
};

std::vector<TraceRow> read_trace(const std::filesystem::path& p) {
  const auto rows = csv_rows(read_file(p));
  EXPECT_FALSE(rows.empty());
  if (rows.empty()) return {};
  EXPECT_EQ(rows[0], (std::vector<std::string>{"t", "x", "y", "z", "q1", "q2", "q3", "q4", "state", "workpiece"}));
  std::vector<TraceRow> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& f = rows[i];
    EXPECT_EQ(f.size(), 10u) << "row " << i;
    if (f.size() != 10) break;
    out.push_back({std::stod(f[0]), std::stod(f[1]), std::stod(f[2]), std::stod(f[3]),
                   {std::stod(f[4]), std::stod(f[5]), std::stod(f[6]), std::stod(f[7])}, f[8], f[9]});
  }
  return out;
}

void expect_physical_trace(const std::string& cell_path, const std::string& extra, double period) {
  const auto cell = nlohmann::json::parse(read_file(cell_path));
  const Arm arm = arm_of(cell);
  const auto trace = temp_dir() / "trace.csv";
  const auto events = temp_dir() / "trace_events.csv";
  const std::string base = "simulate --cell '" + cell_path + "' " + extra;
  const auto r = run_cli(base + " --trace '" + trace.string() + "' --trace-period " + std::to_string(period) +
                         " --events '" + events.string() + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  // The trace does not change the result.
  const auto plain = run_cli(base);
  ASSERT_EQ(plain.status, 0) << plain.err;
  EXPECT_EQ(r.out, plain.out);
  const auto j = nlohmann::json::parse(r.out);
  const auto rows = read_trace(trace);
  ASSERT_FALSE(rows.empty());

  // Rows at k * period up to the end of the run.
  const double duration = j["duration_s"];
  EXPECT_EQ(rows.size(), static_cast<std::size_t>(std::floor(duration / period + 1e-9)) + 1);
  for (std::size_t k = 0; k < rows.size(); ++k) ASSERT_NEAR(rows[k].t, static_cast<double>(k) * period, 1e-9);

  const std::set<std::string> states{"idle", "to_pick", "down", "grip", "up", "to_place", "release"};
  const std::map<std::string, std::set<std::string>> next{
      {"idle", {"to_pick"}}, {"to_pick", {"down"}},       {"down", {"grip"}},
      {"grip", {"up"}},      {"up", {"to_place"}},        {"to_place", {"release"}},
      {"release", {"idle", "to_pick"}}};
  double worst_fk = 0.0;
  const double c = std::cos(arm.yaw);
  const double s = std::sin(arm.yaw);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& w = rows[k];
    ASSERT_TRUE(states.count(w.state)) << w.state;
    EXPECT_EQ(w.piece.empty(), w.state == "idle") << "row " << k;
    // Forward kinematics of the printed joints.
    const double xb = arm.a1 * std::cos(w.q[0]) + arm.a2 * std::cos(w.q[0] + w.q[1]);
    const double yb = arm.a1 * std::sin(w.q[0]) + arm.a2 * std::sin(w.q[0] + w.q[1]);
    worst_fk = std::max({worst_fk, std::abs(arm.bx + c * xb - s * yb - w.x), std::abs(arm.by + s * xb + c * yb - w.y),
                         std::abs(arm.bz + w.q[2] - w.z)});
    for (int q = 0; q < 4; ++q) {
      ASSERT_GE(w.q[q], arm.limits[q].first - 1e-9) << "row " << k;
      ASSERT_LE(w.q[q], arm.limits[q].second + 1e-9) << "row " << k;
    }
    if (k == 0) continue;
    const auto& p = rows[k - 1];
    if (p.state != w.state) {
      ASSERT_TRUE(next.at(p.state).count(w.state)) << p.state << " -> " << w.state << " at " << w.t;
      if (w.state == "to_pick" && p.state == "release") {
        EXPECT_NE(p.piece, w.piece);
      }
    } else {
      EXPECT_EQ(p.piece, w.piece) << "row " << k;
    }
    // Joint velocities by finite differences (a mean of q' cannot exceed its peak).
    for (int q = 0; q < 4; ++q)
      ASSERT_LE(std::abs(w.q[q] - p.q[q]) / (w.t - p.t), arm.vmax[q] * (1.0 + 1e-6)) << "q" << q + 1 << " at " << w.t;
  }
  EXPECT_LT(worst_fk, 1e-6);

  // While gripping, the tool is where the belt has carried the workpiece at the pick instant.
  const auto& belt = cell["conveyor"];
  const double dir = belt["direction"] == "+x" ? 1.0 : -1.0;
  const double entry = belt["entry_x"];
  const double speed = belt["speed"];
  const double surface = belt["surface_z"];
  const auto ev = csv_rows(read_file(events));
  const auto col = columns(ev[0]);
  std::map<std::string, std::array<double, 3>> at_pick;
  std::size_t picked = 0;
  for (std::size_t i = 1; i < ev.size(); ++i) {
    if (ev[i][col.at("outcome")] != "picked") continue;
    ++picked;
    const double arrival = std::stod(ev[i][col.at("arrival_time")]);
    const double pick_time = std::stod(ev[i][col.at("pick_time")]);
    const double y = std::stod(ev[i][col.at("y")]);
    const std::array<double, 3> p{entry + dir * speed * (pick_time - arrival), y, surface};
    at_pick[ev[i][col.at("id")]] = p;
    // The new columns say the same.
    EXPECT_NEAR(std::stod(ev[i][col.at("piece_x_at_pick")]), p[0], 1e-6);
    EXPECT_NEAR(std::stod(ev[i][col.at("piece_y_at_pick")]), p[1], 1e-9);
    EXPECT_NEAR(std::stod(ev[i][col.at("piece_z_at_pick")]), p[2], 1e-9);
  }
  ASSERT_GT(picked, 5u);
  std::set<std::string> seen;
  for (const auto& w : rows) {
    if (w.state != "grip") continue;
    ASSERT_TRUE(at_pick.count(w.piece)) << w.piece;
    const auto& p = at_pick.at(w.piece);
    EXPECT_NEAR(w.x, p[0], 1e-6) << "piece " << w.piece << " at " << w.t;
    EXPECT_NEAR(w.y, p[1], 1e-6);
    EXPECT_NEAR(w.z, p[2], 1e-6);
    seen.insert(w.piece);
  }
  EXPECT_EQ(seen.size(), picked);  // a 50 ms grip spans rows at 10 ms
}

TEST(CliSimulateTrace, TraceIsPhysicalOnTheDefaultCell) {
  expect_physical_trace(std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json",
                        "--count 30 --seed 3 --stream poisson --rate 12", 0.01);
}

TEST(CliSimulateTrace, TraceIsPhysicalOnAMirroredBeltAndATurnedBase) {
  expect_physical_trace(kGolden + "/cells/mirrored.json", "--count 25 --seed 2 --stream burst --rate 15 --policy edf",
                        0.01);
  expect_physical_trace(kGolden + "/cells/turned_base.json", "--count 20 --seed 8 --rate 9 --policy stf", 0.007);
}

TEST(CliSimulateTrace, BadTraceOptionsAreRefusedNamingTheOption) {
  const auto dir = temp_dir() / "trace_errors";
  std::filesystem::create_directories(dir);
  const std::string t = (dir / "t.csv").string();
  expect_usage_error("simulate --count 5 --trace '" + t + "' --trace-period 0", "--trace-period");
  expect_usage_error("simulate --count 5 --trace '" + t + "' --trace-period -0.01", "--trace-period");
  expect_usage_error("simulate --count 5 --trace '" + t + "' --trace-period 0.00001", "--trace-period");
  expect_usage_error("simulate --count 5 --trace '" + t + "' --trace-period 7200", "--trace-period");
  expect_usage_error("simulate --count 5 --trace '" + t + "' --trace-period nan", "--trace-period: 'nan' is not a finite");
  expect_usage_error("simulate --count 5 --trace '" + t + "' --trace-period ''", "--trace-period: '' is empty");
  expect_usage_error("simulate --count 5 --trace ''", "--trace");
  expect_usage_error("simulate --count 5 --trace '" + t + "' --trace-period abc", "--trace-period");
  expect_usage_error("simulate --count 5 --trace-period 0.1", "--trace-period");
  expect_usage_error("simulate --count 5 --trace /nonexistent/dir/t.csv", "--trace");
  expect_usage_error("simulate --table4 --trace '" + t + "'", "--trace");
  // Too many rows: refused before simulating (200,000 pieces at 10/min last 1.2e6 s, 1.2e8 rows),
  // an existing file is left as it was and no temporary file remains.
  write_file(t, "keep me\n");
  expect_usage_error("simulate --count 200000 --rate 10 --trace '" + t + "'", "--trace-period >= 0.24 ");
  EXPECT_EQ(read_file(t), "keep me\n");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
  // A coarse period fits.
  const auto ok = run_cli("simulate --count 2000 --rate 10 --trace '" + t + "' --trace-period 1");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

}  // namespace
}  // namespace pickline
