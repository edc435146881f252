// Calibration <-> JSON (the edge). Strict like the cell file: every member required, unknown
// members rejected, each error names the JSON pointer and the allowed range.
#include "pickline/camera/calibration_json.hpp"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace pickline::camera {

namespace {

using json = nlohmann::json;
using ordered = nlohmann::ordered_json;

struct ReadError {
  std::string pointer;
  std::string message;
};

[[noreturn]] void fail(const std::string& pointer, const std::string& message) { throw ReadError{pointer, message}; }

std::string join(std::initializer_list<const char*> names) {
  std::string out;
  for (const char* n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

void check_members(const json& j, const std::string& pointer, std::initializer_list<const char*> members) {
  const std::string where = pointer.empty() ? "/" : pointer;
  if (!j.is_object()) fail(where, fmt::format("{} must be an object, got {}", where, j.type_name()));
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* m : members) known = known || it.key() == m;
    if (!known)
      fail(pointer + "/" + it.key(),
           fmt::format("{}/{} is not a member of {} (allowed: {})", pointer, it.key(), where, join(members)));
  }
  for (const char* m : members)
    if (!j.contains(m)) fail(pointer + "/" + m, fmt::format("{}/{} is missing", pointer, m));
}

double number(const json& j, const std::string& pointer) {
  if (!j.is_number()) fail(pointer, fmt::format("{} must be a number, got {}", pointer, j.type_name()));
  return j.get<double>();
}

int integer(const json& j, const std::string& pointer) {
  if (!j.is_number_integer())
    fail(pointer, fmt::format("{} must be an integer, got {}", pointer, j.is_number() ? j.dump() : j.type_name()));
  const auto v = j.get<long long>();
  if (v < -1000000000LL || v > 1000000000LL) fail(pointer, fmt::format("{} is out of range, got {}", pointer, v));
  return static_cast<int>(v);
}

template <std::size_t N>
std::array<double, N> numbers(const json& j, const std::string& pointer) {
  if (!j.is_array() || j.size() != N)
    fail(pointer, fmt::format("{} must be an array of {} numbers, got {}", pointer, N,
                              j.is_array() ? fmt::format("{} elements", j.size()) : std::string(j.type_name())));
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = number(j[i], fmt::format("{}/{}", pointer, i));
  return out;
}

Calibration read_object(const json& j, const std::string& p) {
  check_members(j, p,
                {"image_width", "image_height", "pattern", "homography", "lens", "board_pose", "rms_px", "rms_mm",
                 "views"});
  Calibration c;
  c.image_width = integer(j["image_width"], p + "/image_width");
  c.image_height = integer(j["image_height"], p + "/image_height");
  check_members(j["pattern"], p + "/pattern", {"cols", "rows", "square"});
  c.pattern.cols = integer(j["pattern"]["cols"], p + "/pattern/cols");
  c.pattern.rows = integer(j["pattern"]["rows"], p + "/pattern/rows");
  c.pattern.square = number(j["pattern"]["square"], p + "/pattern/square");
  c.homography = numbers<9>(j["homography"], p + "/homography");
  if (!j["lens"].is_null()) {
    check_members(j["lens"], p + "/lens", {"fx", "fy", "cx", "cy", "distortion"});
    LensModel lens;
    lens.fx = number(j["lens"]["fx"], p + "/lens/fx");
    lens.fy = number(j["lens"]["fy"], p + "/lens/fy");
    lens.cx = number(j["lens"]["cx"], p + "/lens/cx");
    lens.cy = number(j["lens"]["cy"], p + "/lens/cy");
    lens.distortion = numbers<5>(j["lens"]["distortion"], p + "/lens/distortion");
    c.lens = lens;
  }
  check_members(j["board_pose"], p + "/board_pose", {"x", "y", "angle"});
  c.board_pose.x = number(j["board_pose"]["x"], p + "/board_pose/x");
  c.board_pose.y = number(j["board_pose"]["y"], p + "/board_pose/y");
  c.board_pose.angle = number(j["board_pose"]["angle"], p + "/board_pose/angle");
  c.rms_px = number(j["rms_px"], p + "/rms_px");
  c.rms_mm = number(j["rms_mm"], p + "/rms_mm");
  c.views = integer(j["views"], p + "/views");
  if (auto v = c.validate(); !v.ok()) {
    // validate() names members relative to the calibration object ("homography/8"): make them pointers.
    fail(p + "/" + v.field, fmt::format("{}/{}", p, v.message));
  }
  return c;
}

ordered write_object(const Calibration& c) {
  ordered j;
  j["image_width"] = c.image_width;
  j["image_height"] = c.image_height;
  j["pattern"] = ordered{{"cols", c.pattern.cols}, {"rows", c.pattern.rows}, {"square", c.pattern.square}};
  j["homography"] = c.homography;
  if (c.lens) {
    j["lens"] = ordered{{"fx", c.lens->fx},
                        {"fy", c.lens->fy},
                        {"cx", c.lens->cx},
                        {"cy", c.lens->cy},
                        {"distortion", c.lens->distortion}};
  } else {
    j["lens"] = nullptr;
  }
  j["board_pose"] = ordered{{"x", c.board_pose.x}, {"y", c.board_pose.y}, {"angle", c.board_pose.angle}};
  j["rms_px"] = c.rms_px;
  j["rms_mm"] = c.rms_mm;
  j["views"] = c.views;
  return j;
}

template <class F>
CalibrationLoadResult guarded(F&& body) {
  CalibrationLoadResult r;
  try {
    r.calibration = body();
  } catch (const ReadError& e) {
    r.error = Validation::invalid(e.pointer, e.message);
  } catch (const json::exception& e) {
    r.error = Validation::invalid("/", fmt::format("not valid JSON: {}", e.what()));
  }
  return r;
}

}  // namespace

CalibrationLoadResult parse_calibration_json(std::string_view text) {
  return guarded([&] {
    const json j = json::parse(text);
    check_members(j, "", {"format", "version", "calibration"});
    if (!j["format"].is_string() || j["format"].get<std::string>() != kCalibrationFormatName)
      fail("/format", fmt::format("/format must be \"{}\", got {}", kCalibrationFormatName, j["format"].dump()));
    const int version = integer(j["version"], "/version");
    if (version < 1 || version > kCalibrationFormatVersion)
      fail("/version", fmt::format("/version must be in [1, {}], got {}", kCalibrationFormatVersion, version));
    return read_object(j["calibration"], "/calibration");
  });
}

CalibrationLoadResult parse_calibration_object_json(std::string_view object_text, std::string_view pointer) {
  return guarded([&] { return read_object(json::parse(object_text), std::string(pointer)); });
}

CalibrationLoadResult load_calibration_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    CalibrationLoadResult r;
    r.error = Validation::invalid("file", fmt::format("cannot read calibration file '{}'", path.string()));
    return r;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  auto r = parse_calibration_json(ss.str());
  if (!r.ok()) r.error.message = fmt::format("{}: {}", path.string(), r.error.message);
  return r;
}

std::string to_json_object_text(const Calibration& calibration) { return write_object(calibration).dump(2); }

std::string to_json_text(const Calibration& calibration) {
  ordered j;
  j["format"] = kCalibrationFormatName;
  j["version"] = kCalibrationFormatVersion;
  j["calibration"] = write_object(calibration);
  return j.dump(2) + "\n";
}

Validation save_calibration_file(const Calibration& calibration, const std::filesystem::path& path) {
  if (auto v = calibration.validate(); !v.ok()) return v;
  std::ofstream out(path, std::ios::binary);
  if (!out) return Validation::invalid("file", fmt::format("cannot write calibration file '{}'", path.string()));
  out << to_json_text(calibration);
  if (!out) return Validation::invalid("file", fmt::format("cannot write calibration file '{}'", path.string()));
  return Validation::valid();
}

}  // namespace pickline::camera
