// The comparison study API: the shipped layout loads, every method runs on every case, the
// summaries are consistent with the cases, and bad layouts are reported with their JSON field.
#include "pickline/pick/comparison_study.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "level_move_reference.hpp"

namespace pickline::pick {
namespace {

const std::string kLayout = std::string(PICKLINE_SOURCE_DIR) + "/resources/comparison_layout.json";

TEST(ComparisonStudy, ShippedLayoutHasThePapersSets) {
  const LayoutLoadResult r = load_comparison_layout(kLayout);
  ASSERT_TRUE(r.ok()) << r.error.message;
  EXPECT_EQ(r.layout.place_points.size(), 4u);
  EXPECT_EQ(r.layout.workpieces.size(), 9u);
  ASSERT_EQ(r.layout.sets.size(), 13u);
  EXPECT_EQ(r.layout.sets[0].name, "T1(a)");
  EXPECT_DOUBLE_EQ(r.layout.sets[2].conveyor_velocity, 200.0);
  EXPECT_DOUBLE_EQ(r.layout.sets[2].up_height, 60.0);
  for (std::size_t i = 5; i < 13; ++i) {
    EXPECT_EQ(r.layout.sets[i].group, "table2");
    EXPECT_DOUBLE_EQ(r.layout.sets[i].conveyor_velocity, 100.0);
    EXPECT_DOUBLE_EQ(r.layout.sets[i].up_height, 80.0);
  }
}

TEST(ComparisonStudy, RunsEveryMethodOnEveryCase) {
  const LayoutLoadResult r = load_comparison_layout(kLayout);
  ASSERT_TRUE(r.ok());
  ComparisonOptions options;
  options.timing_repeats = 1;
  const ComparisonReport rep = run_comparison(r.layout, options);
  ASSERT_EQ(rep.cases.size(), 13u * 36u * 3u);
  ASSERT_EQ(rep.summaries.size(), 13u * 3u);
  std::size_t proposed_matches = 0, references_checked = 0, reachable = 0, blocked_by_rule = 0;
  for (const ComparisonCase& c : rep.cases) {
    EXPECT_EQ(c.case_index, c.place_index * 9 + c.workpiece_index);
    if (c.method == Method::Proposed) proposed_matches += c.matches_reference ? 1 : 0;
    if (c.method == Method::Exhaustive) {
      // The reference itself, checked by the independent scan (level_move_reference.hpp, not the
      // library's methods): a pick is in time and its level move not blocked, and no pick is
      // clearly feasible earlier (or at all, when it says unreachable).
      const PredictionResult& res = c.result;
      const double t_end = res.reachable ? res.pick_time - 1e-7 : testing::window_exit_time(c.input);
      EXPECT_LT(testing::first_clearly_feasible(c.input, 0.0, t_end), 0.0)
          << c.set << " case " << c.case_index;
      if (res.reachable) {
        ++reachable;
        EXPECT_GE(testing::time_slack(c.input, res.pick_time), -1e-9) << c.set << " case " << c.case_index;
        EXPECT_FALSE(testing::independent_level_move(c.input, res.pick_point).clearly_blocked)
            << c.set << " case " << c.case_index;
      }
      const double t0 = testing::earliest_in_time(c.input);
      if (t0 >= 0.0 &&
          testing::independent_level_move(c.input, testing::workpiece_at(c.input, t0)).clearly_blocked)
        ++blocked_by_rule;
      ++references_checked;
    }
    EXPECT_GE(c.solve_ns, 0.0);
  }
  EXPECT_EQ(proposed_matches, 13u * 36u);
  EXPECT_EQ(references_checked, 13u * 36u);
  EXPECT_GT(reachable, 13u * 36u / 2);
  // The layout's lanes y = 120 / 260 mm and place points on the other side of the base: the level
  // move to the earliest pick in time often enters the inner circle (r_min = 150).
  EXPECT_GT(blocked_by_rule, 0u);
  std::printf(
      "[ info ] %zu of %zu reference picks reachable; the inner circle blocks the earliest pick in time in "
      "%zu\n",
      reachable, references_checked, blocked_by_rule);
  for (const ComparisonSummary& s : rep.summaries) {
    EXPECT_EQ(s.cases, 36u);
    EXPECT_LE(s.reachable, s.cases);
    double sum = 0.0;
    std::size_t n = 0;
    for (const ComparisonCase& c : rep.cases)
      if (c.set == s.set && c.method == s.method && c.result.reachable) sum += c.result.t_total, ++n;
    EXPECT_EQ(n, s.reachable);
    if (n > 0) {
      EXPECT_NEAR(s.mean_t_total, sum / static_cast<double>(n), 1e-12);
    }
  }
}

TEST(ComparisonStudy, BlendedDoorRunsTheSameCasesWithTheBlendedModel) {
  // --door blended: every case with door = Blended and arch heights 25 % of the set's heights
  // (or the given ones); proposed == exhaustive in every case; each case's pick is never later
  // than the sequential run's (T_total(blended) <= eq. (1) for r = 0, the layout's radius).
  const LayoutLoadResult r = load_comparison_layout(kLayout);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.layout.blend_radius, 0.0);
  ComparisonOptions seq;
  seq.timing_repeats = 1;
  seq.methods = {Method::Proposed};
  ComparisonOptions bl = seq;
  bl.door = path::DoorKind::Blended;
  bl.methods = {Method::Proposed, Method::Exhaustive};
  ASSERT_TRUE(validate_comparison_options(r.layout, bl).ok());
  const ComparisonReport a = run_comparison(r.layout, seq);
  const ComparisonReport b = run_comparison(r.layout, bl);
  ASSERT_EQ(b.cases.size(), 2 * a.cases.size());
  std::size_t k = 0;
  for (const ComparisonCase& c : b.cases) {
    EXPECT_EQ(c.input.door, path::DoorKind::Blended);
    const ComparisonSet& set = r.layout.sets[c.set_index];
    EXPECT_EQ(c.input.arch, (path::ArchHeights{0.25 * set.up_height, 0.25 * set.down_height}));
    EXPECT_TRUE(c.matches_reference) << c.set << " case " << c.case_index;
    if (c.method != Method::Proposed) continue;
    const ComparisonCase& s = a.cases[k++];
    ASSERT_EQ(s.case_index, c.case_index);
    if (s.result.reachable) {
      ASSERT_TRUE(c.result.reachable);
      EXPECT_LE(c.result.pick_time, s.result.pick_time + 1e-9);
    }
  }
  for (const ComparisonSummary& s : b.summaries) EXPECT_EQ(s.door, path::DoorKind::Blended);
  // Given heights are used as given, and checked against every set's tops.
  bl.start_height = 10.0;
  bl.end_height = 30.0;
  const ComparisonReport g = run_comparison(r.layout, bl);
  EXPECT_EQ(g.cases.front().input.arch, (path::ArchHeights{10.0, 30.0}));
  bl.start_height = 70.0;  // above the 60 mm of T1(c)
  const Validation v = validate_comparison_options(r.layout, bl);
  EXPECT_EQ(v.field, "start_height");
  EXPECT_NE(v.message.find("(0, 60]"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("T1(c)"), std::string::npos) << v.message;
  EXPECT_NE(v.message.find("70"), std::string::npos) << v.message;
  bl.start_height = 0.0;
  EXPECT_EQ(validate_comparison_options(r.layout, bl).field, "start_height");
}

TEST(ComparisonStudy, BadLayoutsNameTheField) {
  EXPECT_EQ(parse_comparison_layout("{").error.field, "layout");
  EXPECT_EQ(parse_comparison_layout("[]").error.field, "layout");
  const std::string area = R"("area": {"base": [0, 0], "r_min": 150, "r_max": 600, "x_min": -350, "x_max": 350})";
  const std::string pts = R"("place_points": [[0, -300]], "workpieces": [[-500, 300]])";
  LayoutLoadResult r = parse_comparison_layout("{" + area + ", " + pts + R"(, "sets": []})");
  EXPECT_EQ(r.error.field, "/sets");
  r = parse_comparison_layout("{" + area + ", " + pts +
                              R"(, "sets": [{"F": 400, "a_max": 1000, "j_max": 30000, "v_c": 500, "l_up": 80, "l_down": 80}]})");
  EXPECT_EQ(r.error.field, "/sets/0/v_c");
  r = parse_comparison_layout("{" + area + R"(, "place_points": [[0]], "workpieces": [[-500, 300]], "sets": []})");
  EXPECT_EQ(r.error.field, "/place_points/0");
  r = parse_comparison_layout(R"({"area": {"base": [0, 0], "r_min": 700, "r_max": 600, "x_min": -350, "x_max": 350}})");
  EXPECT_EQ(r.error.field, "/area/r_min");
  EXPECT_FALSE(load_comparison_layout("/nonexistent/layout.json").ok());
  EXPECT_FALSE(load_comparison_layout(PICKLINE_SOURCE_DIR).ok());  // a directory
}

// Issue 8, section 8: layout errors in the layout's own keys, every place point and workpiece
// validated, unique set names, a required robot base, duplicate keys and overflowing numbers.
TEST(ComparisonStudy, LayoutErrorsUseTheLayoutsKeysAndCoverEveryValue) {
  const std::string area = R"("area": {"base": [0, 0], "r_min": 150, "r_max": 600, "x_min": -350, "x_max": 350})";
  const std::string set = R"({"name": "A", "F": 400, "a_max": 1000, "j_max": 30000, "v_c": 100, "l_up": 80, "l_down": 80})";
  auto layout = [&](const std::string& places, const std::string& pieces, const std::string& sets) {
    return "{" + area + R"(, "place_points": )" + places + R"(, "workpieces": )" + pieces + R"(, "sets": )" + sets +
           "}";
  };
  ASSERT_TRUE(parse_comparison_layout(layout("[[0, -300]]", "[[-500, 300]]", "[" + set + "]")).ok());
  // Not only the first place point and workpiece are checked.
  LayoutLoadResult r = parse_comparison_layout(layout("[[0, -300], [2e6, 0]]", "[[-500, 300]]", "[" + set + "]"));
  EXPECT_EQ(r.error.field, "/place_points/1/0") << r.error.message;
  r = parse_comparison_layout(layout("[[0, -300]]", "[[-500, 300], [0, -3e6]]", "[" + set + "]"));
  EXPECT_EQ(r.error.field, "/workpieces/1/1") << r.error.message;
  // The message names the layout's keys, not PredictionInput's fields.
  r = parse_comparison_layout(layout("[[0, -300]]", "[[-500, 300]]",
                                     R"([{"F": 0, "a_max": 1000, "j_max": 30000, "v_c": 100, "l_up": 80, "l_down": 80}])"));
  EXPECT_EQ(r.error.field, "/sets/0/F");
  EXPECT_EQ(r.error.message.rfind("/sets/0/F", 0), 0u) << r.error.message;
  r = parse_comparison_layout(layout("[[0, -300]]", "[[-500, 300]]",
                                     R"([{"F": 400, "a_max": 1000, "j_max": 30000, "v_c": 500, "l_up": 80, "l_down": 80}])"));
  for (const char* internal : {"limits.", "conveyor_velocity", "up_height", "effector", "workpiece."})
    EXPECT_EQ(r.error.message.find(internal), std::string::npos) << r.error.message;
  EXPECT_NE(r.error.message.find("/sets/0/F"), std::string::npos) << r.error.message;
  r = parse_comparison_layout(layout("[[0, -300]]", "[[-500, 300]]",
                                     R"([{"F": 400, "a_max": 1000, "j_max": 30000, "v_c": 100, "l_up": 0, "l_down": 80}])"));
  EXPECT_EQ(r.error.field, "/sets/0/l_up") << r.error.message;
  // Two sets of one name would share one summary row.
  r = parse_comparison_layout(layout("[[0, -300]]", "[[-500, 300]]", "[" + set + ", " + set + "]"));
  EXPECT_EQ(r.error.field, "/sets/1/name") << r.error.message;
  // The robot base is required (no silent (0, 0)).
  r = parse_comparison_layout(
      R"({"area": {"r_min": 150, "r_max": 600, "x_min": -350, "x_max": 350}, "place_points": [[0, -300]], )"
      R"("workpieces": [[-500, 300]], "sets": [)" + set + "]}");
  EXPECT_EQ(r.error.field, "/area/base") << r.error.message;
  // A duplicate key and a number overflow name where they are.
  r = parse_comparison_layout(layout("[[0, -300]]", "[[-500, 300]]",
                                     R"([{"F": 400, "F": 500, "a_max": 1000, "j_max": 30000, "v_c": 100, "l_up": 80, "l_down": 80}])"));
  EXPECT_EQ(r.error.field, "/sets/0/F") << r.error.message;
  EXPECT_NE(r.error.message.find("twice"), std::string::npos) << r.error.message;
  r = parse_comparison_layout(layout("[[0, -300], [5, 1e400]]", "[[-500, 300]]", "[" + set + "]"));
  EXPECT_EQ(r.error.field, "/place_points/1/1") << r.error.message;
  std::string deep(100000, '[');
  r = parse_comparison_layout(R"({"description": )" + deep);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error.message.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace pickline::pick
