#pragma once
//! \file The comparison study of the paper's simulation section: every method over a layout of
//! place points (effector start E) x workpiece coordinates (D) for each parameter set (Table 1,
//! Table 2). resources/comparison_layout.json is the documented default layout.
//! JSON parsing lives in comparison_layout_json.cpp (the edge); run_comparison is pure.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pickline/common/validation.hpp"
#include "pickline/pick/prediction.hpp"

namespace pickline::pick {

//! One parameter set (a row of Table 1 or Table 2).
struct ComparisonSet {
  std::string name;                 //!< e.g. "T1(a)", "T2-1"
  std::string group;                //!< "table1" or "table2"
  path::DoorPathLimits limits;      //!< F, a_max, J_max (vertical = level unless given)
  double conveyor_velocity{100.0};  //!< v_c [mm/s]
  double up_height{80.0};           //!< L_up [mm]
  double down_height{80.0};         //!< L_down [mm]
};

//! The layout: area, place points, workpiece coordinates and parameter sets.
struct ComparisonLayout {
  std::string description;          //!< free text from the file
  PickArea area;                    //!< workspace annulus + window
  double blend_radius{0.0};         //!< r for every case [mm]
  std::vector<Point2> place_points; //!< effector start positions E [mm] (the paper: 4)
  std::vector<Point2> workpieces;   //!< workpiece positions D when predicting [mm] (the paper: 9)
  std::vector<ComparisonSet> sets;  //!< parameter sets
};

//! Result of loading a layout.
struct LayoutLoadResult {
  ComparisonLayout layout;  //!< valid when ok()
  Validation error;         //!< field (JSON path) and message otherwise
  [[nodiscard]] bool ok() const noexcept { return error.ok(); }
};

//! Parses layout JSON text (see resources/comparison_layout.json for the schema).
[[nodiscard]] LayoutLoadResult parse_comparison_layout(std::string_view json_text);
//! Reads and parses a layout file.
[[nodiscard]] LayoutLoadResult load_comparison_layout(const std::string& file_path);

//! One case (set x place point x workpiece) solved by one method.
struct ComparisonCase {
  std::string set;              //!< set name
  std::size_t set_index{0};     //!< index into layout.sets
  std::size_t case_index{0};    //!< place_index * workpieces + workpiece_index
  std::size_t place_index{0};   //!< index into layout.place_points
  std::size_t workpiece_index{0};  //!< index into layout.workpieces
  Method method{Method::Proposed};  //!< method
  PredictionInput input;        //!< the problem
  PredictionResult result;      //!< the answer
  double solve_ns{0.0};         //!< median wall time of one prediction [ns]
  bool matches_reference{false};  //!< same reachability and pick time (1e-6 s) as exhaustive
};

//! Per set and method.
struct ComparisonSummary {
  std::string set;              //!< set name
  Method method{Method::Proposed};  //!< method
  std::size_t cases{0};         //!< number of cases
  std::size_t reachable{0};     //!< cases with a pick
  double mean_t_total{0.0};     //!< mean T_total over reachable cases [s]
  double mean_pick_time{0.0};   //!< mean pick time T (T_total + wait) over reachable cases [s]
  path::DoorKind door{path::DoorKind::Sequential};  //!< door model of the run
  double mean_solve_ns{0.0};    //!< mean of the per-case median solve times [ns]
  std::size_t matches_reference{0};  //!< cases equal to exhaustive
  std::size_t later_than_reference{0};  //!< reachable cases with a later pick than exhaustive
};

//! Options of run_comparison.
struct ComparisonOptions {
  std::vector<Method> methods{Method::Proposed, Method::Ni, Method::Exhaustive};  //!< methods
  int timing_repeats{15};       //!< repetitions per case for the median solve time, >= 1
  path::DoorKind door{path::DoorKind::Sequential};  //!< door model of every case (PredictionInput::door)
  //! Blended: start height of every case [mm], in (0, L_up] of each set; empty = 25 % of the set's L_up
  std::optional<double> start_height;
  //! Blended: end height of every case [mm], in (0, L_down] of each set; empty = 25 % of the set's L_down
  std::optional<double> end_height;
};

//! Fraction of the top height used for the arch heights the options leave empty [-].
inline constexpr double kDefaultArchFraction = 0.25;

//! The arch heights run_comparison uses for `set` (the options' or 25 % of the set's heights).
[[nodiscard]] path::ArchHeights comparison_arch(const ComparisonSet& set, const ComparisonOptions& options) noexcept;

//! Checks the options against the layout: timing_repeats >= 1, the door a known one, and given
//! arch heights in (0, top] for every set ("start_height" / "end_height", naming the set).
[[nodiscard]] Validation validate_comparison_options(const ComparisonLayout& layout, const ComparisonOptions& options);

//! Everything the study produced.
struct ComparisonReport {
  std::vector<ComparisonCase> cases;         //!< set-major, then case, then method
  std::vector<ComparisonSummary> summaries;  //!< set-major, then method
};

//! Runs every method over every case of the layout.
[[nodiscard]] ComparisonReport run_comparison(const ComparisonLayout& layout,
                                              const ComparisonOptions& options = {});

}  // namespace pickline::pick
