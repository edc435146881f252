// Issue 8 on the real binary: `predict` on a cell is the one cell-to-problem mapping (either belt
// direction, cell-frame input and output), its errors name the flag and the cell's JSON pointer,
// and malformed cell files are refused with exit status 2 naming the pointer (simulate, predict).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace pickline {
namespace {

using testing::read_file;
using testing::run_cli;
using testing::temp_dir;
using testing::write_file;

const std::string kDefaultCell = std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json";

void expect_one_line_error(const testing::CliRun& r, const std::string& needle) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

std::string write_cell(const std::string& name, const std::string& text) {
  const auto path = temp_dir() / name;
  write_file(path, text);
  return path.string();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(CliCellMapping, FlagErrorsNameTheFlagAndThePointer) {
  const std::string base = "predict --effector 20,-300 --workpiece -500,300 ";
  expect_one_line_error(run_cli(base + "--vmax -50"),
                        "--vmax (/motion/max_velocity): F (level max velocity) must be a finite number in "
                        "[1e-06, 1e+07] mm/s, got -50");
  // A subnormal is refused by the strict number parser before the cell sees it (issue 8 section 6).
  expect_one_line_error(run_cli(base + "--vc 1e-320"), "--vc: '1e-320' is too small to be represented");
  expect_one_line_error(run_cli(base + "--vc 1e-7"), "--vc (/conveyor/speed): v_c (conveyor speed)");
  expect_one_line_error(run_cli(base + "--vc 1e-7"), "[0.001, 5000] mm/s, got 1e-07");
  expect_one_line_error(run_cli(base + "--vc 450"), "less than /motion/max_velocity");
  expect_one_line_error(run_cli(base + "--x-min 900 --x-max 1000"), "/pick_window");
  expect_one_line_error(run_cli("predict --effector 0,-300,500 --workpiece -500,300"), "--effector (effector.z)");
  expect_one_line_error(run_cli(base + "--cell '" + temp_dir().string() + "'"), "is a directory");
}

TEST(CliCellMapping, NegativeBeltCellIsPredictedInTheCellFrame) {
  // The default cell turned by pi about z (every x and y negated, base yaw + pi, belts -x) is the
  // same machine: its pick for the turned state is the turned pick of the default cell.
  auto j = nlohmann::ordered_json::parse(read_file(kDefaultCell));
  j["robot"]["base"]["yaw"] = 1.5707963267948966 - 3.141592653589793;
  j["conveyor"]["direction"] = "-x";
  j["conveyor"]["center_y"] = -400.0;
  j["conveyor"]["entry_x"] = 1200.0;
  j["camera"]["fov_x_min"] = 700.0;
  j["camera"]["fov_x_max"] = 900.0;
  j["output"]["direction"] = "-x";
  j["output"]["center_y"] = -200.0;
  for (auto& p : j["output"]["place_points"]) {
    p["x"] = -p["x"].get<double>();
    p["y"] = -p["y"].get<double>();
  }
  const std::string turned = write_cell("turned.json", j.dump(2));
  const auto a = run_cli("predict --cell '" + kDefaultCell + "' --effector -150,200 --workpiece -600,420");
  const auto b = run_cli("predict --cell '" + turned + "' --effector 150,-200 --workpiece 600,-420");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ASSERT_TRUE(ja.at("reachable").get<bool>());
  ASSERT_TRUE(jb.at("reachable").get<bool>());
  EXPECT_EQ(jb.at("frame"), "cell");
  EXPECT_EQ(jb.at("pick").at("x").get<double>(), -ja.at("pick").at("x").get<double>());
  EXPECT_EQ(jb.at("pick").at("y").get<double>(), -ja.at("pick").at("y").get<double>());
  EXPECT_EQ(jb.at("pick_time").get<double>(), ja.at("pick_time").get<double>());
  // The workpiece moved towards -x by v_c T.
  EXPECT_NEAR(jb.at("pick").at("x").get<double>(), 600.0 - 100.0 * jb.at("pick_time").get<double>(), 1e-9);
  // Critical points are in the cell frame too: on the workpiece's line y = -420.
  for (const auto& p : jb.at("critical_points")) EXPECT_EQ(p.at("y").get<double>(), -420.0);
}

TEST(CliCellMapping, MalformedCellFilesExitTwoNamingThePointer) {
  const std::string text = read_file(kDefaultCell);
  // 100,000 nested arrays at /version: refused, not dumped (it used to overflow the stack).
  const std::string nested = write_cell(
      "nested.json", replaced(text, "\"version\": 4", "\"version\": " + std::string(100000, '[') + std::string(100000, ']')));
  for (const char* command : {"simulate --count 5 --cell", "predict --effector 0,200 --workpiece -600,400 --cell"}) {
    const auto r = run_cli(std::string(command) + " '" + nested + "'");
    expect_one_line_error(r, "/version/0/0/0");
    EXPECT_LT(r.err.size(), 600u);
  }
  expect_one_line_error(
      run_cli("simulate --count 5 --cell '" +
              write_cell("overflow.json", replaced(text, "\"max_jerk\": 15000.0", "\"max_jerk\": 1e400")) + "'"),
      "/motion/max_jerk must be a finite number");
  expect_one_line_error(
      run_cli("simulate --count 5 --cell '" +
              write_cell("duplicate.json", replaced(text, "\"max_jerk\": 15000.0", "\"max_jerk\": 1.0, \"max_jerk\": 2.0")) +
              "'"),
      "/motion/max_jerk is a duplicate key");
  expect_one_line_error(run_cli("simulate --count 5 --cell '" + temp_dir().string() + "'"), "is a directory");
  expect_one_line_error(
      run_cli("simulate --count 5 --cell '" +
              write_cell("newline.json", replaced(text, "\"method\": \"proposed\"", "\"method\": \"a\\nerror: b\"")) + "'"),
      "got \"a\\nerror: b\"");
  expect_one_line_error(
      run_cli("simulate --count 5 --cell '" +
              write_cell("denormal.json", replaced(text, "\"speed\": 100.0", "\"speed\": 1e-320")) + "'"),
      "/conveyor/speed: v_c (conveyor speed) must be a finite number in [0.001, 5000] mm/s, got 1e-320");
  // A window beside the workspace: simulate refuses it as predict does.
  const std::string beside = write_cell("beside.json", replaced(text, "\"x_min\": -350.0,\n    \"x_max\": 350.0",
                                                                "\"x_min\": 900.0,\n    \"x_max\": 1000.0"));
  expect_one_line_error(run_cli("simulate --count 5 --cell '" + beside + "'"), "the pick area is empty");
  expect_one_line_error(run_cli("predict --effector 0,200 --workpiece -600,400 --cell '" + beside + "'"),
                        "the pick area is empty");
}

TEST(CliCellMapping, AFileSavedByTheGuiRunsInTheCli) {
  // The GUI adds its document state as /workbench (docs/cell-format.md); the CLI reads the cell.
  auto j = nlohmann::ordered_json::parse(read_file(kDefaultCell));
  j["workbench"] = {{"effector", {{"x", 20.0}, {"y", -300.0}}}, {"workpiece", {{"x", -500.0}, {"y", 300.0}}}};
  const std::string path = write_cell("gui_saved.json", j.dump(2));
  const auto a = run_cli("predict --cell '" + path + "' --effector 20,-300 --workpiece -500,300");
  const auto b = run_cli("predict --cell '" + kDefaultCell + "' --effector 20,-300 --workpiece -500,300");
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
}

}  // namespace
}  // namespace pickline
