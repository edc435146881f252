// The vision commands of pickline-cli on the real binary: calibrate (checkerboards drawn with a
// known mapping), detect (camera-simulator snapshots with their ground truth, images drawn here),
// detect-bench, acquire and track over image folders, and every bad input.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "board_drawing.hpp"
#include "cli_runner.hpp"
#include "pickline/camera/calibration_json.hpp"
#include "scene_drawing.hpp"

namespace pickline {
namespace {

using testing::read_file;
using testing::run_cli;
using testing::temp_dir;
using testing::write_file;
namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

void expect_error(const std::string& args, int status, const std::string& names) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.status, status) << args << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos) << args << " -> " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// Runs the camera simulator; returns its start line.
nlohmann::json run_sim(const std::string& args) {
  const auto out = temp_dir() / "sim.out";
  const std::string cmd = std::string("'") + PICKLINE_CAMERA_SIM + "' " + args + " > " + q(out) + " 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return nlohmann::json::parse(read_file(out));
}

cv::Matx33d similarity(double scale, double angle_deg, double tx, double ty) {
  const double a = angle_deg * 3.14159265358979323846 / 180.0;
  return cv::Matx33d(scale * std::cos(a), -scale * std::sin(a), tx, scale * std::sin(a), scale * std::cos(a), ty, 1e-5, -1e-5, 1.0);
}

fs::path drawn_board(const std::string& name, const cv::Matx33d& H) {
  const auto path = temp_dir() / name;
  cv::imwrite(path.string(), testing::board_image(9, 6, 20.0, H, {1280, 1024}));
  return path;
}

// A calibration file for the camera simulator's default camera, made by `calibrate` from the
// simulator's own checkerboard snapshot at the board pose it reports.
fs::path sim_calibration() {
  static const fs::path cal = [] {
    const auto board = temp_dir() / "sim-board.png";
    const auto start = run_sim("--checkerboard --snapshot " + q(board));
    const auto& p = start["board_pose"];
    const auto out = temp_dir() / "sim-cal.json";
    const auto r = run_cli("calibrate --image " + q(board) + " --pattern 9x7 --square 20 --board-pose " +
                           std::to_string(p["x_mm"].get<double>()) + "," + std::to_string(p["y_mm"].get<double>()) + "," +
                           std::to_string(p["angle_deg"].get<double>()) + " --out " + q(out));
    EXPECT_EQ(r.status, 0) << r.err;
    return out;
  }();
  return cal;
}

}  // namespace

TEST(CliCalibrate, HomographyOfADrawnBoard) {
  const cv::Matx33d H = similarity(5.0, 3.0, 210.0, 190.0);
  const auto img = drawn_board("board-a.png", H);
  const auto out = temp_dir() / "cal-a.json";
  const auto r = run_cli("calibrate --image " + q(img) + " --pattern 9x6 --square 20 --board-pose 300,50,90 --out " + q(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["views"], 1);
  EXPECT_TRUE(j["lens"].is_null());
  EXPECT_LT(j["rms_px"].get<double>(), 0.1);
  // The printed homography maps the drawn corners' pixels to their board coordinates.
  std::array<double, 9> h{};
  for (int i = 0; i < 9; ++i) h[static_cast<std::size_t>(i)] = j["homography"][i].get<double>();
  for (int jj = 0; jj < 6; ++jj)
    for (int i = 0; i < 9; ++i) {
      const auto px = testing::apply(H, i * 20.0, jj * 20.0);
      const double w = h[6] * px.x + h[7] * px.y + h[8];
      EXPECT_NEAR((h[0] * px.x + h[1] * px.y + h[2]) / w, i * 20.0, 0.03);
      EXPECT_NEAR((h[3] * px.x + h[4] * px.y + h[5]) / w, jj * 20.0, 0.03);
    }
  // The file: versioned, the board pose in rad.
  const auto f = nlohmann::json::parse(read_file(out));
  EXPECT_EQ(f["format"], "pickline-camera-calibration");
  EXPECT_EQ(f["version"], 1);
  EXPECT_NEAR(f["calibration"]["board_pose"]["angle"].get<double>(), 3.14159265358979323846 / 2, 1e-12);
  EXPECT_EQ(f["calibration"]["image_width"], 1280);
}

TEST(CliCalibrate, ErrorsNameTheInput) {
  const auto board = drawn_board("board-b.png", similarity(5.0, -2.0, 200.0, 200.0));
  const auto blank = temp_dir() / "blank.png";
  cv::imwrite(blank.string(), cv::Mat(1024, 1280, CV_8UC1, cv::Scalar(80)));
  expect_error("calibrate --image " + q(blank) + " --pattern 9x6 --square 20", 1, "blank.png");
  expect_error("calibrate --image " + q(blank) + " --pattern 9x6 --square 20", 1, "not found");
  expect_error("calibrate --image " + q(board) + " --image " + q(board) + " --pattern 9x6 --square 20", 2, "too few views");
  expect_error("calibrate --image " + q(temp_dir() / "nope.png") + " --pattern 9x6 --square 20", 2, "nope.png");
  expect_error("calibrate --image " + q(board) + " --pattern 9by6 --square 20", 2, "--pattern");
  expect_error("calibrate --image " + q(board) + " --pattern 9x6 --square 0", 2, "--square");
  expect_error("calibrate --image " + q(board) + " --pattern 9x6 --square 20 --board-pose 1,2", 2, "--board-pose");
  expect_error("calibrate --pattern 9x6 --square 20", 2, "--image");
}

TEST(CliCalibrate, IntoACellFileKeepsTheRestAndEveryCommandReadsIt) {
  const cv::Matx33d H = similarity(5.0, 3.0, 210.0, 190.0);
  const auto img = drawn_board("board-cell.png", H);
  // A cell file as the GUI saves it: the cell plus its /workbench document state.
  auto cell = nlohmann::json::parse(read_file(fs::path(PICKLINE_SOURCE_DIR) / "resources" / "default_cell.json"));
  cell["workbench"] = {{"effector", {{"x", 120.5}, {"y", 300.0}}}, {"note", "kept"}};
  const auto cell_path = temp_dir() / "calibrated-cell.json";
  write_file(cell_path, cell.dump(2));
  const auto out = temp_dir() / "cal-cell.json";
  auto r = run_cli("calibrate --image " + q(img) + " --pattern 9x6 --square 20 --board-pose 300,50,90 --out " + q(out) +
                   " --cell " + q(cell_path));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["cell"], cell_path.string());
  // The member is the calibration file's inner object; everything else is as it was.
  auto written = nlohmann::json::parse(read_file(cell_path));
  const auto file = nlohmann::json::parse(read_file(out));
  EXPECT_EQ(written["camera"]["calibration"], file["calibration"]);
  EXPECT_NEAR(written["camera"]["calibration"]["board_pose"]["angle"].get<double>(), 3.14159265358979323846 / 2, 1e-12);
  auto rest = written;
  rest["camera"].erase("calibration");
  EXPECT_EQ(rest, cell);
  // The planner's commands read the calibrated cell (the camera member is part of the format).
  r = run_cli("simulate --count 5 --cell " + q(cell_path));
  EXPECT_EQ(r.status, 0) << r.err;
  // detect takes the calibration from the cell: the board's corners are on the calibrated grid,
  // so a detection of the drawn board image is in mm (the board itself is no workpiece: none).
  r = run_cli("detect --image " + q(img) + " --cell " + q(cell_path));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["frame"]["calibrated"].get<bool>());
  // Calibrating again replaces the member (a second pose) and keeps the file valid.
  r = run_cli("calibrate --image " + q(img) + " --pattern 9x6 --square 20 --board-pose 10,20,0 --cell " + q(cell_path));
  ASSERT_EQ(r.status, 0) << r.err;
  written = nlohmann::json::parse(read_file(cell_path));
  EXPECT_DOUBLE_EQ(written["camera"]["calibration"]["board_pose"]["x"].get<double>(), 10.0);
  EXPECT_EQ(written["workbench"], cell["workbench"]);
  // Bad targets: named, and the image is not even calibrated (the file is left as it was).
  expect_error("calibrate --image " + q(img) + " --pattern 9x6 --square 20 --cell " + q(temp_dir() / "none.json"), 2, "--cell");
  auto broken = cell;
  broken["motion"]["max_velocity"] = -5;
  const auto broken_path = temp_dir() / "broken-cell.json";
  write_file(broken_path, broken.dump(2));
  expect_error("calibrate --image " + q(img) + " --pattern 9x6 --square 20 --cell " + q(broken_path), 2, "/motion/max_velocity");
  EXPECT_EQ(nlohmann::json::parse(read_file(broken_path)), broken);
  // A board seen by a camera of another size than the cell's (1280 x 1024 px): refused naming the
  // field and both sizes; neither the cell nor --out is written.
  const auto big = temp_dir() / "board-1600.png";
  cv::imwrite(big.string(), testing::board_image(9, 6, 20.0, H, {1600, 1200}));
  const auto before = read_file(cell_path);
  const auto big_out = temp_dir() / "cal-1600.json";
  fs::remove(big_out);
  expect_error("calibrate --image " + q(big) + " --pattern 9x6 --square 20 --out " + q(big_out) + " --cell " + q(cell_path), 2,
               "/camera/calibration/image_width: calibration image width must be 1280 px, the cell camera's width "
               "(calibration 1600 x 1200 px, cell camera 1280 x 1024 px), got 1600");
  EXPECT_EQ(read_file(cell_path), before);
  EXPECT_FALSE(fs::exists(big_out));
  // Without --cell the same image calibrates (the size only matters to a cell).
  EXPECT_EQ(run_cli("calibrate --image " + q(big) + " --pattern 9x6 --square 20").status, 0);
}

TEST(CliDetect, CameraSimulatorSnapshotsAgainstTheirTruth) {
  const auto cal = sim_calibration();
  int checked = 0;
  for (const char* format : {"--mono", "--color"})
    for (double t : {6.0, 9.3, 12.7}) {
      const auto img = temp_dir() / "snap.png";
      const auto truth = temp_dir() / "snap.jsonl";
      run_sim(std::string(format) + " --rate 40 --seed 5 --time " + std::to_string(t) + " --snapshot " + q(img) + " --truth " + q(truth));
      const auto r = run_cli("detect --image " + q(img) + " --calib " + q(cal));
      ASSERT_EQ(r.status, 0) << r.err;
      const auto j = nlohmann::json::parse(r.out);
      EXPECT_EQ(j["frame"]["width"], 1280);
      EXPECT_EQ(j["frame"]["angle_frame"], "belt");
      const auto line = nlohmann::json::parse(read_file(truth));
      for (const auto& w : line["workpieces"]) {
        const nlohmann::json* best = nullptr;
        double bd = 1e9;
        for (const auto& d : j["detections"]) {
          const double dist = std::hypot(d["x_mm"].get<double>() - w["x_mm"].get<double>(), d["y_mm"].get<double>() - w["y_mm"].get<double>());
          if (dist < bd) bd = dist, best = &d;
        }
        if (w["visible"] == "full" && bd < 0.5) {
          EXPECT_EQ((*best)["kind"], w["kind"]) << format << " t=" << t;
          EXPECT_FALSE((*best)["partial"].get<bool>());
          ++checked;
        } else if (w["visible"] == "full") {
          // Wholly inside but within the blur of the edge: then it is reported as partial.
          ASSERT_NE(best, nullptr);
          EXPECT_TRUE((*best)["partial"].get<bool>()) << format << " t=" << t << " " << w.dump();
        }
      }
    }
  EXPECT_GE(checked, 6);
}

TEST(CliDetect, DrawnImageWithoutCalibrationAndWithACellFile) {
  testing::DrawnScene s;
  s.mm_per_px = 0.2;
  s.rgb = testing::background(testing::Background::Blotchy, {1024, 768}, 3);
  s.pieces = {{sim::WorkpieceKind::RedSquare, 300, 300, 0.2}, {sim::WorkpieceKind::BlueTriangle, 700, 400, 1.0}};
  for (const auto& p : s.pieces) testing::draw_piece(s.rgb, p, s.mm_per_px);
  cv::Mat bgr;
  cv::cvtColor(s.rgb, bgr, cv::COLOR_RGB2BGR);
  const auto img = temp_dir() / "drawn.png";
  cv::imwrite(img.string(), bgr);
  auto r = run_cli("detect --image " + q(img));
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["detections"].size(), 2u);
  EXPECT_EQ(j["frame"]["angle_frame"], "image");
  EXPECT_FALSE(j["frame"]["calibrated"].get<bool>());
  EXPECT_EQ(j["detections"][0]["kind"], "red_square");  // left to right
  EXPECT_EQ(j["detections"][1]["kind"], "blue_triangle");
  EXPECT_FALSE(j["detections"][0].contains("x_mm"));
  EXPECT_NEAR(j["detections"][0]["x_px"].get<double>(), 300.0, 0.2);
  // A cell file carrying the calibration at /camera/calibration: belt and cell positions.
  auto cell = nlohmann::json::parse(read_file(fs::path(PICKLINE_SOURCE_DIR) / "resources" / "default_cell.json"));
  camera::Calibration cal = s.calibration();
  cell["camera"]["calibration"] = nlohmann::json::parse(camera::to_json_object_text(cal));
  const auto cell_path = temp_dir() / "cell-with-calibration.json";
  write_file(cell_path, cell.dump(2));
  r = run_cli("detect --image " + q(img) + " --cell " + q(cell_path));
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  const auto& d = j["detections"][0];
  EXPECT_NEAR(d["x_mm"].get<double>(), 300 * 0.2, 0.05);
  EXPECT_NEAR(d["y_mm"].get<double>(), -300 * 0.2, 0.05);
  // Default cell: belt entry at x = -1200, centre line y = 400, +x belt.
  EXPECT_NEAR(d["x_cell_mm"].get<double>(), -1200 + 60.0, 0.05);
  EXPECT_NEAR(d["y_cell_mm"].get<double>(), 400 - 60.0, 0.05);
  EXPECT_NEAR(d["area_mm2"].get<double>(), 400.0, 8.0);
  // A bad member there is named by its pointer.
  cell["camera"]["calibration"]["views"] = 0;
  write_file(cell_path, cell.dump(2));
  expect_error("detect --image " + q(img) + " --cell " + q(cell_path), 2, "/camera/calibration/views");
}

TEST(CliDetect, BadInput) {
  const auto cal = sim_calibration();
  const auto garbage = temp_dir() / "garbage.png";
  write_file(garbage, "not an image");
  expect_error("detect --image " + q(garbage), 2, "garbage.png");
  const auto empty = temp_dir() / "empty.png";
  write_file(empty, "");
  expect_error("detect --image " + q(empty), 2, "empty");
  expect_error("detect --image " + q(temp_dir() / "missing.png"), 2, "missing.png");
  const auto small = temp_dir() / "small.png";
  cv::imwrite(small.string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(40)));
  expect_error("detect --image " + q(small) + " --calib " + q(temp_dir() / "no-cal.json"), 2, "no-cal.json");
  expect_error("detect --image " + q(small) + " --calib " + q(cal), 2, "640 x 480");
  expect_error("detect --image " + q(small) + " --calib " + q(cal), 2, "1280 x 1024");
  const auto bad_cal = temp_dir() / "bad-cal.json";
  write_file(bad_cal, "{\"format\": \"pickline-camera-calibration\", \"version\": 1}");
  expect_error("detect --image " + q(small) + " --calib " + q(bad_cal), 2, "/calibration");
  expect_error("detect", 2, "--image");
}

TEST(CliDetectBench, ShortRunReportsTheFigures) {
  const auto r = run_cli("detect-bench --frames 40 --kind red_square --format both");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const auto& run : j["runs"]) {
    EXPECT_EQ(run["kind"], "red_square");
    EXPECT_GT(run["instances"].get<int>(), 20);
    EXPECT_EQ(run["detection_rate"].get<double>(), 1.0);
    EXPECT_EQ(run["classification_rate"].get<double>(), 1.0);
    EXPECT_LT(run["position_error_mm"]["p99"].get<double>(), 0.5);
    EXPECT_EQ(run["duplicate_reports"], 0);
  }
  expect_error("detect-bench --kind banana", 2, "banana");
}

TEST(CliAcquireTrack, FolderOfSimulatorFramesGivesOneLinePerWorkpiece) {
  // Twelve consecutive 30 fps frames from the simulator (a folder source), starting at t0.
  const auto dir = temp_dir() / "frames";
  fs::create_directories(dir);
  const double t0 = 8.0;
  std::map<long long, nlohmann::json> truth_by_count;
  for (int k = 0; k < 12; ++k) {
    const auto img = dir / ("f" + std::to_string(100 + k) + ".png");
    const auto truth = temp_dir() / "f.jsonl";
    run_sim("--rate 40 --seed 5 --exposure-us 4000 --time " + std::to_string(t0 + k / 30.0) + " --snapshot " + q(img) + " --truth " + q(truth));
    const auto line = nlohmann::json::parse(read_file(truth));
    truth_by_count[line["encoder_count"].get<long long>()] = line;
  }
  auto r = run_cli("acquire --source dir:" + q(dir) + " --frames 100");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 12);
  EXPECT_EQ(j["lost"], 0);
  EXPECT_EQ(j["state"], "disconnected");  // end of the folder
  EXPECT_EQ(j["width"], 1280);
  // track: folder timestamps are index / 30 s; --time-offset puts them on the simulator's clock.
  r = run_cli("track --source dir:" + q(dir) + " --calib " + q(sim_calibration()) + " --frames 100 --time-offset " + std::to_string(t0));
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  int n = 0;
  std::set<long long> ids;
  while (std::getline(lines, line)) {
    unsigned long long id = 0;
    char kind[32] = {};
    double x = 0, y = 0, a = 0;
    long long count = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%llu,%31[a-z_],%lf,%lf,%lf,%lld", &id, kind, &x, &y, &a, &count), 6) << line;
    EXPECT_TRUE(ids.insert(static_cast<long long>(id)).second) << "duplicate id " << id;
    // The truth of the frame whose encoder count was latched.
    ASSERT_TRUE(truth_by_count.count(count)) << line;
    bool matched = false;
    for (const auto& w : truth_by_count[count]["workpieces"])
      if (std::hypot(w["x_mm"].get<double>() - x, w["y_mm"].get<double>() - y) < 0.3) {
        EXPECT_EQ(w["kind"], std::string(kind));
        matched = true;
      }
    EXPECT_TRUE(matched) << line;
    ++n;
  }
  EXPECT_GE(n, 1);
  const auto summary = nlohmann::json::parse(r.err);
  EXPECT_EQ(summary["frames"], 12);
  EXPECT_EQ(summary["reports"], n);
  expect_error("acquire --source dir:" + q(temp_dir() / "no-such-folder"), 1, "no-such-folder");
  expect_error("acquire --source usb:x", 2, "usb");
  expect_error("track --source dir:" + q(dir), 2, "--calib");
}

TEST(CliSimulateVision, VisionIsTheCameraOfTheLineSimulation) {
  // Eight red squares at 10 per minute: the pipeline renders, detects and tracks every one, so none
  // is "not detected", and the simulation picks them (below the cycle capacity of ~12/min).
  auto r = run_cli("simulate-vision --count 8 --rate 10 --kind red_square --seed 4");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["generated"], 8);
  EXPECT_EQ(j["vision"]["entered_view"], 8);
  EXPECT_EQ(j["vision"]["reported"], 8);
  EXPECT_EQ(j["vision"]["wrong_kind"], 0);
  EXPECT_EQ(j["miss_causes"]["not_detected"], 0);
  EXPECT_EQ(j["picked"], 8);
  EXPECT_LT(j["vision"]["position_error_mm"]["p99"].get<double>(), 0.5);
  EXPECT_EQ(j["vision"]["format"], "Mono8");
  // Colour frames: the same pieces.
  r = run_cli("simulate-vision --count 3 --rate 30 --kind blue_triangle --pixel-format color");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["vision"]["reported"], 3);
  EXPECT_EQ(j["miss_causes"]["not_detected"], 0);
  // Touching pieces are one blob (docs/vision.md, limits): a burst with no gap makes vision miss
  // some, and exactly those are the simulation's "not detected".
  r = run_cli("simulate-vision --count 12 --stream burst --burst-size 4 --burst-spacing 0.05 --rate 20 --kind white_round");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["vision"]["not_reported"].get<int>(), 0) << r.out;
  EXPECT_EQ(j["miss_causes"]["not_detected"], j["vision"]["not_reported"]) << r.out;
  EXPECT_EQ(j["vision"]["reported"].get<int>() + j["vision"]["not_reported"].get<int>(), 12);
  expect_error("simulate-vision --pixel-format bayer", 2, "--pixel-format");
  expect_error("simulate-vision --exposure-ms 100", 2, "--exposure-ms");
  expect_error("simulate-vision --exposure-ms 5x", 2, "--exposure-ms");
  expect_error("simulate-vision --noise nan", 2, "--noise");
  expect_error("simulate-vision --count 0", 2, "--count");
  expect_error("simulate-vision --count 20000", 2, "--count");
  // 1,000 pieces at 1 per minute are 1,000 min of belt: ~1.8 million frames at 30 frames/s, refused
  // before one is rendered.
  expect_error("simulate-vision --count 1000 --rate 1", 2, "camera frames");
}

TEST(CliAcquireTrack, ServeNeedsAValidAddress) {
  const auto dir = temp_dir() / "serve-frames";
  fs::create_directories(dir);
  expect_error("track --source dir:" + q(dir) + " --calib " + q(sim_calibration()) + " --serve nowhere", 2, "--serve");
  expect_error("track --source dir:" + q(dir) + " --calib " + q(sim_calibration()) + " --serve 127.0.0.1:99999", 2, "--serve");
  expect_error("track --source dir:" + q(dir) + " --calib " + q(sim_calibration()) + " --serve 300.1.2.3:5030", 1, "300.1.2.3");
}

}  // namespace pickline
