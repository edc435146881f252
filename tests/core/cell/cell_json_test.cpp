// Cell model: the default cell, exact save/load round trips, and bad files rejected with the JSON
// pointer of the offending value and its allowed range.
#include "property_env.hpp"
#include "pickline/cell/cell_json.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "pickline/cell/cell.hpp"
#include "pickline/cell/cell_fields.hpp"
#include "pickline/cell/pick_problem.hpp"
#include "pickline/sim/line_simulation.hpp"

namespace pc = pickline::cell;
using nlohmann::ordered_json;

namespace {

// Seed and count from PICKLINE_SEED / PICKLINE_CASES (tests/support/property_env.hpp).
std::uint64_t test_seed() { return pickline::testing::property_seed(4242); }
int test_cases(int fallback) {
  return std::max(1, static_cast<int>(pickline::testing::property_cases(static_cast<std::size_t>(fallback))));
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream b;
  b << in.rdbuf();
  return b.str();
}

// The default cell's JSON with one value replaced (pointer -> new value).
std::string mutated(const std::string& pointer, const ordered_json& value) {
  auto j = ordered_json::parse(pc::default_cell_json());
  j[ordered_json::json_pointer(pointer)] = value;
  return j.dump(2);
}

}  // namespace

TEST(Cell, DefaultIsValidAndModelsTable1a) {
  const pc::Cell c = pc::default_cell();
  EXPECT_TRUE(c.validate().ok()) << c.validate().message;
  EXPECT_EQ(c, pc::Cell{});
  EXPECT_DOUBLE_EQ(c.motion.max_velocity, 450.0);
  EXPECT_DOUBLE_EQ(c.motion.max_acceleration, 1000.0);
  EXPECT_DOUBLE_EQ(c.motion.max_jerk, 15000.0);
  EXPECT_DOUBLE_EQ(c.conveyor.speed, 100.0);
  EXPECT_DOUBLE_EQ(c.heights.up_height, 80.0);
  EXPECT_DOUBLE_EQ(c.heights.down_height, 80.0);
  EXPECT_EQ(c.output.place_points.size(), 4u);
}

TEST(Cell, ShippedResourceEqualsTheBuiltInCell) {
  const auto text = read_file(std::filesystem::path(PICKLINE_SOURCE_DIR) / "resources" / "default_cell.json");
  EXPECT_EQ(text, pc::default_cell_json());
  const auto loaded =
      pc::load_cell_file(std::filesystem::path(PICKLINE_SOURCE_DIR) / "resources" / "default_cell.json");
  ASSERT_TRUE(loaded.ok()) << loaded.error.message;
  EXPECT_EQ(loaded.cell, pc::default_cell());
}

TEST(Cell, SaveLoadRoundTripIsExact) {
  pc::Cell c;
  c.name = "round trip \"quoted\" \xc3\xa9";
  c.robot.base.yaw = 0.1 + 0.2;  // not exactly representable in short decimal
  c.motion.max_jerk = 1.0 / 3.0 * 1e5;
  c.heights.vertical_limits = pickline::motion::MotionLimits{300.0, 900.0, 9000.0};
  c.heights.arc_radius = 12.5;
  c.conveyor.direction = pc::BeltDirection::NegativeX;
  c.conveyor.entry_x = 1200.0;
  c.camera.fov_x_min = 700.0;
  c.camera.fov_x_max = 900.0;
  c.strategy.method = pickline::pick::Method::Ni;
  c.strategy.policy = pc::SchedulingPolicy::ShortestTime;
  c.strategy.joint_limit_handling = pickline::kinematics::JointLimitHandling::Reject;
  c.strategy.elbow_rule = pickline::kinematics::ElbowRule::PreferNegative;
  c.output.place_points.push_back({0.0, 220.0, -5.0});
  ASSERT_TRUE(c.validate().ok()) << c.validate().message;
  const std::string text = pc::to_json_text(c);
  const auto back = pc::parse_cell_json(text);
  ASSERT_TRUE(back.ok()) << back.error.message;
  EXPECT_EQ(back.cell, c);
  EXPECT_EQ(pc::to_json_text(back.cell), text);

  const auto path =
      std::filesystem::temp_directory_path() / ("pickline_cell_test_" + std::to_string(::getpid()) + ".json");
  ASSERT_TRUE(pc::save_cell_file(c, path).ok());
  const auto loaded = pc::load_cell_file(path);
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded.cell, c);
  EXPECT_EQ(read_file(path), text);
  std::filesystem::remove(path);
}

TEST(Cell, BadFilesNameTheJsonPath) {
  struct Case {
    std::string pointer;
    ordered_json value;
    std::string field;
    std::string in_message;
  };
  const std::vector<Case> cases{
      {"/robot/link_lengths/0", -3.0, "/robot/link_lengths/0", "[0.001, 100000] mm, got -3"},
      {"/robot/link_lengths/1", "long", "/robot/link_lengths/1", "must be a number"},
      {"/robot/link_lengths", ordered_json::array({1.0}), "/robot/link_lengths", "array of 2"},
      {"/robot/joint_limits/1/max", -3.0, "/robot/joint_limits/1/max", "greater than"},
      {"/robot/joint_max_velocity/2", 0.0, "/robot/joint_max_velocity/2", "q3 max velocity (Z)"},
      {"/robot/base/yaw", 4.0, "/robot/base/yaw", "[-3.14159, 3.14159] rad"},
      {"/motion/max_velocity", 0.0, "/motion/max_velocity", "mm/s"},
      {"/heights/arc_radius", 90.0, "/heights/arc_radius", "min(L_up, L_down)"},
      {"/heights/vertical_limits", ordered_json{{"max_velocity", 1.0}},
       "/heights/vertical_limits/max_acceleration", "missing"},
      {"/conveyor/speed", 500.0, "/conveyor/speed", "less than /motion/max_velocity"},
      {"/conveyor/direction", "up", "/conveyor/direction", "\"+x\", \"-x\""},
      {"/conveyor/entry_x", -800.0, "/conveyor/entry_x", "upstream"},
      {"/camera/miss_probability", 1.5, "/camera/miss_probability", "[0, 1]"},
      {"/camera/fov_x_max", -950.0, "/camera/fov_x_max", "greater than"},
      {"/pick_window/x_max", -400.0, "/pick_window/x_max", "greater than"},
      {"/output/place_points/2/x", 900.0, "/output/place_points/2", "outside the robot's workspace"},
      {"/output/place_points/1/z", 100.0, "/output/place_points/1/z", "below"},
      {"/output/place_points", ordered_json::array(), "/output/place_points", "1 to 1000"},
      {"/strategy/method", "magic", "/strategy/method", "\"proposed\", \"ni\", \"exhaustive\""},
      {"/strategy/sample_period", 0.0, "/strategy/sample_period", "[1e-05, 0.1] s"},
      {"/version", 5, "/version", "[1, 4] (this build reads versions 1 to 4), got 5"},
      {"/version", 3, "/heights/door", "/heights/door is not a member of /heights"},
      {"/heights/door", "arched", "/heights/door", "one of \"sequential\", \"blended\""},
      {"/heights/pick_arch/start_height", 0.0, "/heights/pick_arch/start_height", "(0, 1000] mm, got 0"},
      {"/heights/place_arch/end_height", 1001.0, "/heights/place_arch/end_height", "(0, 1000] mm"},
      {"/strategy/pick_mode", "moving", "/strategy/pick_mode", "\"static\", \"tracking\""},
      {"/version", 2, "/line", "/line is not a member of /"},
      {"/strategy/horizon", 11, "/strategy/horizon", "[1, 10]"},
      {"/strategy/policy", "best", "/strategy/policy", "\"horizon\""},
      {"/line/pitch", 0.5, "/line/pitch", "[1, 100000] mm"},
      {"/version", 1, "/heights/up_height", "not a member of a version 1 file"},
      {"/version", 0, "/version", "[1, 4]"},
      {"/version", 1.5, "/version", "integer"},
      {"/format", "other", "/format", "pickline-cell"},
      {"/robot/typo", 1.0, "/robot/typo", "not a member"},
      {"/conveyor/surface_z", 500.0, "/conveyor/surface_z", "Z range"},
      {"/motion/max_velocity", -50.0, "/motion/max_velocity", "F (level max velocity) must be a finite number in "
                                                                  "[1e-06, 1e+07] mm/s, got -50"},
      // Lower bounds keep every result finite (docs/cell-format.md, "Lower bounds").
      {"/conveyor/speed", 1e-320, "/conveyor/speed", "[0.001, 5000] mm/s, got 1e-320"},
      {"/camera/frame_rate", 1e-300, "/camera/frame_rate", "[0.001, 10000] 1/s"},
      {"/heights/down_height", 5e-324, "/heights/down_height", "got 5e-324"},
      {"/robot/joint_max_acceleration/1", 1e-9, "/robot/joint_max_acceleration/1", "[1e-06, 1e+09] rad/s^2"},
      // A pick window beside the workspace: the pick area is empty (simulate and predict refuse).
      {"/pick_window/x_min", 2000.0, "/pick_window/x_max", "greater than"},
      {"/pick_window", ordered_json{{"x_min", 700.0}, {"x_max", 900.0}}, "/pick_window", "pick area is empty"},
      // Echoed text stays on one line.
      {"/conveyor/direction", "+x\nerror: forged", "/conveyor/direction", "got \"+x\\nerror: forged\""},
      {"/strategy/method", std::string(5000, 'a'), "/strategy/method", "aaa..."},
  };
  for (const auto& c : cases) {
    const auto r = pc::parse_cell_json(mutated(c.pointer, c.value));
    ASSERT_FALSE(r.ok()) << c.pointer;
    EXPECT_EQ(r.error.field, c.field) << c.pointer << ": " << r.error.message;
    EXPECT_NE(r.error.message.find(c.in_message), std::string::npos) << c.pointer << ": " << r.error.message;
    EXPECT_NE(r.error.message.find(c.field), std::string::npos) << r.error.message;
    EXPECT_EQ(r.error.message.find('\n'), std::string::npos) << r.error.message;
    EXPECT_LT(r.error.message.size(), 600u) << r.error.message;
  }
  // Missing member.
  auto j = ordered_json::parse(pc::default_cell_json());
  j["camera"].erase("frame_rate");
  auto r = pc::parse_cell_json(j.dump());
  EXPECT_EQ(r.error.field, "/camera/frame_rate");
  // Not JSON at all, wrong root type, empty text.
  EXPECT_EQ(pc::parse_cell_json("{\"format\": ").error.field, "/");
  EXPECT_EQ(pc::parse_cell_json("[1, 2]").error.field, "/");
  EXPECT_EQ(pc::parse_cell_json("").error.field, "/");
  // Missing file.
  const auto missing = pc::load_cell_file("/nonexistent/dir/cell.json");
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error.message.find("cannot read"), std::string::npos);
}

TEST(Cell, SaveRefusesInvalidCells) {
  pc::Cell c;
  c.conveyor.belt_width = -1.0;
  const auto v =
      pc::save_cell_file(c, std::filesystem::temp_directory_path() / "pickline_never_written.json");
  EXPECT_EQ(v.field, "/conveyor/belt_width");
  EXPECT_FALSE(
      std::filesystem::exists(std::filesystem::temp_directory_path() / "pickline_never_written.json"));
}

// Property: random corruptions of the default file (random numeric values incl. huge, negative
// and zero, wrong types, nulls, deleted members) never crash; every rejection names a JSON pointer
// that exists in the default document (or "/"); a deleted object member is always rejected naming
// exactly its pointer; every acceptance round-trips exactly.
TEST(CellProperty, CorruptedFilesAreRejectedCleanly) {
  std::mt19937_64 rng(test_seed());
  const auto base = ordered_json::parse(pc::default_cell_json());
  const auto flat = base.flatten();
  // Every pointer of the default document: the leaves and every object or array above them.
  std::set<std::string> existing{"/"};
  std::vector<std::string> pointers;
  for (auto it = flat.begin(); it != flat.end(); ++it) {
    std::string p = it.key();
    while (!p.empty() && existing.insert(p).second) {
      pointers.push_back(p);
      p = p.substr(0, p.rfind('/'));
    }
  }
  std::uniform_int_distribution<std::size_t> pick(0, pointers.size() - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = test_cases(3000);
  int rejected = 0, deleted_members = 0;
  for (int i = 0; i < n; ++i) {
    ordered_json j = base;
    const std::string p = pointers[pick(rng)];
    const ordered_json::json_pointer ptr(p);
    const double mode = u(rng);
    bool deleted_member = false;
    if (mode < 0.4) {
      const double scale = std::pow(10.0, -6.0 + 16.0 * u(rng));
      j[ptr] = (u(rng) < 0.5 ? -1.0 : 1.0) * scale;
    } else if (mode < 0.55) {
      j[ptr] = "x";
    } else if (mode < 0.7) {
      j[ptr] = nullptr;
    } else if (mode < 0.8) {
      j[ptr] = 0;
    } else {
      // Delete the member (or array element).
      ordered_json& parent = j[ptr.parent_pointer()];
      if (parent.is_object()) {
        parent.erase(ptr.back());
        deleted_member = true;
        ++deleted_members;
      } else {
        parent.erase(static_cast<std::size_t>(std::stoul(ptr.back())));
      }
    }
    const auto r = pc::parse_cell_json(j.dump());
    if (deleted_member) {
      ASSERT_FALSE(r.ok()) << p;
      ASSERT_EQ(r.error.field, p) << r.error.message;
      ASSERT_NE(r.error.message.find("missing"), std::string::npos) << r.error.message;
    }
    if (!r.ok()) {
      ++rejected;
      ASSERT_TRUE(existing.count(r.error.field)) << "mutated " << p << ": " << r.error.field << ": " << r.error.message;
      ASSERT_FALSE(r.error.message.empty());
      ASSERT_EQ(r.error.message.find('\n'), std::string::npos);
    } else {
      ASSERT_TRUE(r.cell.validate().ok());
      ASSERT_EQ(pc::parse_cell_json(pc::to_json_text(r.cell)).cell, r.cell);
    }
  }
  EXPECT_GT(rejected, n / 4);
  EXPECT_GT(deleted_members, n / 20);
}

// ---- issue 8, section 8: classes of malformed files -----------------------------------------

TEST(CellFiles, DeepNestingIsRefusedWithItsPointerNotEchoed) {
  // 100,000 nested arrays at /version used to be echoed with a recursive dump (stack overflow).
  auto j = ordered_json::parse(pc::default_cell_json());
  std::string text = j.dump();
  const std::string version = "\"version\":4";
  const auto at = text.find(version);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, version.size(), "\"version\":" + std::string(100000, '[') + std::string(100000, ']'));
  const auto r = pc::parse_cell_json(text);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.field.rfind("/version", 0), 0u) << r.error.field;
  EXPECT_NE(r.error.message.find("nested more than"), std::string::npos) << r.error.message;
  EXPECT_LT(r.error.message.size(), 400u);
  // Objects nest the same way, anywhere.
  std::string objects = "{\"format\":\"pickline-cell\",\"name\":";
  for (int i = 0; i < 50000; ++i) objects += "{\"a\":";
  const auto o = pc::parse_cell_json(objects);
  ASSERT_FALSE(o.ok());
  EXPECT_EQ(o.error.field.rfind("/name/a/a", 0), 0u);
  // A shallow container where a number belongs names its type, never its contents.
  const auto shallow = pc::parse_cell_json(mutated("/version", ordered_json::parse("[[[1, 2, 3]]]")));
  EXPECT_EQ(shallow.error.field, "/version");
  EXPECT_NE(shallow.error.message.find("must be an integer, got array"), std::string::npos) << shallow.error.message;
}

TEST(CellFiles, NumberOverflowNamesItsPointer) {
  const std::string text = pc::default_cell_json();
  for (const std::string& member : {std::string("\"max_jerk\": 15000.0"), std::string("\"x\": -150.0")}) {
    std::string t = text;
    const auto at = t.find(member);
    ASSERT_NE(at, std::string::npos);
    t.replace(at, member.size(), member.substr(0, member.find(':') + 1) + " -1e400");
    const auto r = pc::parse_cell_json(t);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error.field, member[1] == 'm' ? "/motion/max_jerk" : "/output/place_points/0/x");
    EXPECT_NE(r.error.message.find("must be a finite number"), std::string::npos) << r.error.message;
  }
  // In an array: the element's index.
  std::string t = text;
  const auto at = t.find("275.0");
  ASSERT_NE(at, std::string::npos);
  t.replace(at, 5, "1e999");
  EXPECT_EQ(pc::parse_cell_json(t).error.field, "/robot/link_lengths/1");
}

TEST(CellFiles, DuplicateKeysAreRejected) {
  std::string t = pc::default_cell_json();
  const std::string member = "\"max_velocity\": 450.0,";
  const auto at = t.find(member);
  ASSERT_NE(at, std::string::npos);
  t.insert(at, "\"max_velocity\": 300.0, ");
  const auto r = pc::parse_cell_json(t);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.field, "/motion/max_velocity");
  EXPECT_NE(r.error.message.find("duplicate"), std::string::npos) << r.error.message;
  // At the top level too, and a key with a newline is escaped.
  const auto top = pc::parse_cell_json("{\"format\": \"pickline-cell\", \"format\": \"pickline-cell\"}");
  EXPECT_EQ(top.error.field, "/format");
  const auto odd = pc::parse_cell_json("{\"a\\nb\": 1, \"a\\nb\": 2}");
  EXPECT_FALSE(odd.ok());
  EXPECT_EQ(odd.error.message.find('\n'), std::string::npos) << odd.error.message;
}

TEST(CellFiles, TheWorkbenchMemberOfAGuiFileIsAcceptedAndIgnored) {
  // The GUI saves its document state (E, D, v_s, v_e, L) as /workbench next to the cell; the core
  // reads the same cell from such a file, and only insists that the member is an object.
  std::string t = pc::default_cell_json();
  const auto end = t.rfind('}');
  ASSERT_NE(end, std::string::npos);
  std::string with = t.substr(0, end);
  while (!with.empty() && (with.back() == '\n' || with.back() == ' ')) with.pop_back();
  with += ",\n  \"workbench\": {\"effector\": {\"x\": 20, \"y\": -300}, \"anything\": [1, 2]}\n}\n";
  const auto r = pc::parse_cell_json(with);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(pc::to_json_text(r.cell), t);  // the same cell; the member is not written back by the core
  std::string bad = with;
  bad.replace(bad.find("{\"effector\""), std::string("{\"effector\": {\"x\": 20, \"y\": -300}, \"anything\": [1, 2]}").size(), "5");
  const auto b = pc::parse_cell_json(bad);
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error.field, "/workbench");
  EXPECT_NE(b.error.message.find("must be an object"), std::string::npos) << b.error.message;
  // Any other unknown top-level member is still a typo.
  std::string typo = with;
  typo.replace(typo.find("\"workbench\""), 11, "\"workbenh\"");
  EXPECT_FALSE(pc::parse_cell_json(typo).ok());
}

TEST(CellFiles, ADirectoryIsNamedAsSuch) {
  const auto r = pc::load_cell_file(std::filesystem::temp_directory_path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.field, "file");
  EXPECT_NE(r.error.message.find("is a directory"), std::string::npos) << r.error.message;
  EXPECT_EQ(r.error.message.find("JSON"), std::string::npos) << r.error.message;
}

// ---- version 1 files -------------------------------------------------------------------------

TEST(CellVersions, Version1FilesAreMigratedOnRead) {
  // The default cell as version 1 wrote it (/heights/lift_height, /heights/lower_height).
  const auto path = std::filesystem::path(PICKLINE_TEST_DATA_DIR) / "cell_version1_default.json";
  const std::string v1 = read_file(path);
  ASSERT_NE(v1.find("\"lift_height\""), std::string::npos);
  ASSERT_NE(v1.find("\"version\": 1"), std::string::npos);
  const auto r = pc::load_cell_file(path);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.cell, pc::default_cell());
  EXPECT_EQ(r.cell.version, pc::kCellFormatVersion);
  // Written back as the current version with the new names.
  const std::string v2 = pc::to_json_text(r.cell);
  EXPECT_NE(v2.find("\"version\": 4"), std::string::npos);
  EXPECT_NE(v2.find("\"up_height\": 80.0"), std::string::npos);
  EXPECT_NE(v2.find("\"down_height\": 80.0"), std::string::npos);
  EXPECT_EQ(v2.find("lift_height"), std::string::npos);
  // The migration is the renaming only: every other byte is the same.
  // The migration is the renaming plus the members of versions 3 and 4 with their defaults.
  std::string renamed = v1;
  renamed.replace(renamed.find("\"version\": 1"), 12, "\"version\": 4");
  renamed.replace(renamed.find("lift_height"), 11, "up_height");
  renamed.replace(renamed.find("lower_height"), 12, "down_height");
  auto expected = ordered_json::parse(renamed);
  expected["strategy"]["horizon"] = 6;
  expected["strategy"]["pick_mode"] = "static";
  expected["line"] = {{"pitch", 800.0}, {"robots", ordered_json::array()}};
  expected["heights"]["door"] = "sequential";
  expected["heights"]["pick_arch"] = {{"start_height", 20.0}, {"end_height", 20.0}};
  expected["heights"]["place_arch"] = {{"start_height", 20.0}, {"end_height", 20.0}};
  EXPECT_EQ(expected, ordered_json::parse(v2));

  // An error in a version 1 file names the member as the file names it.
  auto j = ordered_json::parse(v1);
  j["heights"]["lift_height"] = -1.0;
  const auto bad = pc::parse_cell_json(j.dump());
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error.field, "/heights/lift_height");
  EXPECT_NE(bad.error.message.find("/heights/lift_height: L_up (up height) must be"), std::string::npos)
      << bad.error.message;
  j["heights"]["lift_height"] = 80.0;
  j["heights"].erase("lower_height");
  EXPECT_EQ(pc::parse_cell_json(j.dump()).error.field, "/heights/lower_height");
  // Version 2 names are not members of version 1, and version 1 names not of version 2.
  j = ordered_json::parse(v1);
  j["heights"]["up_height"] = 80.0;
  EXPECT_EQ(pc::parse_cell_json(j.dump()).error.field, "/heights/up_height");
  auto k = ordered_json::parse(pc::default_cell_json());
  k["heights"]["lift_height"] = 80.0;
  EXPECT_EQ(pc::parse_cell_json(k.dump()).error.field, "/heights/lift_height");
}

// ---- the field table -------------------------------------------------------------------------

TEST(CellFields, TheTableCoversTheFileExactly) {
  const auto flat = ordered_json::parse(pc::default_cell_json()).flatten();
  std::set<std::string> in_file;
  for (auto it = flat.begin(); it != flat.end(); ++it) in_file.insert(it.key());
  std::set<std::string> in_table;
  for (const auto& f : pc::cell_fields()) {
    if (f.pointer.rfind("/line/robots/", 0) == 0) {
      in_table.insert("/line/robots");  // an empty list in the default cell
    } else if (f.pointer.find('*') != std::string_view::npos) {
      for (std::size_t i = 0; i < pc::default_cell().output.place_points.size(); ++i)
        in_table.insert(pc::field_pointer(f, i));
    } else if (f.pointer.rfind("/heights/vertical_limits/", 0) == 0) {
      in_table.insert("/heights/vertical_limits");  // null in the default cell
    } else {
      in_table.insert(std::string(f.pointer));
    }
    EXPECT_FALSE(f.label.empty()) << f.pointer;
    if (f.kind == pc::FieldKind::Number) {
      EXPECT_FALSE(f.unit.empty()) << f.pointer;
      EXPECT_LT(f.range.lo, f.range.hi) << f.pointer;
    }
  }
  EXPECT_EQ(in_table, in_file);
}

TEST(CellFields, EveryRowIsDocumented) {
  const std::string doc = read_file(std::filesystem::path(PICKLINE_SOURCE_DIR) / "docs" / "cell-format.md");
  for (const auto& f : pc::cell_fields()) {
    std::string p(f.pointer);
    for (char& ch : p)
      if (ch == '*') ch = 'i';  // the docs write the list index as i
    const std::string quoted = std::string(1, '`').append(p).append(1, '`');
    EXPECT_NE(doc.find(quoted), std::string::npos) << p << " is not in docs/cell-format.md";
  }
}

TEST(CellFields, PointersFindTheirRow) {
  std::size_t index = 99;
  const auto* f = pc::find_cell_field("/output/place_points/17/z", &index);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->pointer, "/output/place_points/*/z");
  EXPECT_EQ(index, 17u);
  EXPECT_EQ(pc::field_pointer(*f, 17), "/output/place_points/17/z");
  EXPECT_EQ(pc::find_cell_field("/output/place_points/x/z"), nullptr);
  EXPECT_EQ(pc::find_cell_field("/output/place_points/01/z"), nullptr);
  EXPECT_EQ(pc::find_cell_field("/output/place_points//z"), nullptr);
  EXPECT_EQ(pc::find_cell_field("/motion/max_velocity/x"), nullptr);
  ASSERT_NE(pc::find_cell_field("/robot/joint_max_velocity/2"), nullptr);
  EXPECT_EQ(pc::find_cell_field("/robot/joint_max_velocity/2")->label, "q3 max velocity (Z)");
  // Validation and the writer read the values through the same accessors.
  pc::Cell c;
  c.output.place_points[2].y = 210.5;
  EXPECT_EQ(pc::find_cell_field("/output/place_points/2/y")->get(c, 2), 210.5);
  const auto v = pc::check_field(c, *pc::find_cell_field("/motion/max_jerk"));
  EXPECT_TRUE(v.ok());
}

TEST(CellFields, EveryAcceptedCellAtALowerBoundGivesFiniteResults) {
  // Set each number to its lower bound (one at a time); when the cell is still valid, the pick
  // prediction of its problem and a short simulation are finite.
  for (const auto& f : pc::cell_fields()) {
    if (f.kind != pc::FieldKind::Number || f.pointer.find('*') != std::string_view::npos ||
        f.pointer.rfind("/heights/vertical_limits", 0) == 0)
      continue;
    pc::Cell c;
    f.set(c, 0, f.range.lo);
    if (!c.validate().ok()) continue;
    const auto& p0 = c.output.place_points.front();
    const pc::EffectorState e{{p0.x, p0.y, p0.z}};
    const pc::WorkpieceState d{{c.pick_window.x_min - 50.0, c.conveyor.center_y, c.conveyor.surface_z}};
    if (!pc::validate_pick_problem(c, e, d).ok()) continue;
    const auto r = pickline::pick::predict(pc::prediction_input(c, e, d));
    if (r.reachable) {
      EXPECT_TRUE(std::isfinite(r.pick_time) && std::isfinite(r.pick_point.x) && std::isfinite(r.t_total)) << f.pointer;
    }
    pickline::sim::SimulationConfig config;
    config.count = 5;
    const auto s = pickline::sim::simulate(c, config);
    if (!s.ok()) {
      // The only accepted refusal: the bounded joint check (sim::kMaxMoveSamples) of a cell whose
      // limits make a move last longer than the bound allows (e.g. a_max at its lower bound).
      EXPECT_EQ(s.error.field, "/motion") << f.pointer << ": " << s.error.message;
      continue;
    }
    EXPECT_TRUE(std::isfinite(s.stats.duration)) << f.pointer;
    EXPECT_TRUE(std::isfinite(s.stats.picks_per_minute)) << f.pointer;
    EXPECT_TRUE(std::isfinite(s.stats.cycle_mean)) << f.pointer;
  }
}
