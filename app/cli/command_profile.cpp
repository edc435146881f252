// pickline-cli profile / profile-batch: the S-curve planner from the command line.
//
//   profile --distance L --vmax F --amax A --jmax J [--vs V] [--ve V] [--ts T] [--samples FILE.csv]
//     prints one JSON object: duration, segments [t1..t7], v_peak, part, thresholds {R1,R2,R3}
//     (and the assumed maximum velocities, L_min); --samples writes rows t,j,a,v,s.
//   profile-batch --in FILE.csv [--out FILE.csv]
//     columns p0,pf,v0,vf,vmax,amax,jmax in any order (others passed through); appends
//     duration,t1..t7,v_peak,part,error. A row that cannot be planned gets an empty duration and
//     its reason in error; the run goes on.
#include <fmt/format.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.hpp"
#include "csv_table.hpp"
#include "pickline/motion/scurve.hpp"

namespace pickline::cli {
namespace {

using motion::PlanStatus;
using motion::ScurveInput;

// Maps a core field name to the command-line option that sets it.
std::string option_for_field(const std::string& field) {
  if (field.rfind("distance", 0) == 0) return "--distance";
  if (field.rfind("start_velocity", 0) == 0) return "--vs";
  if (field.rfind("end_velocity", 0) == 0) return "--ve";
  if (field.rfind("max_velocity", 0) == 0) return "--vmax";
  if (field.rfind("max_acceleration", 0) == 0) return "--amax";
  if (field.rfind("max_jerk", 0) == 0) return "--jmax";
  if (field.rfind("sample_period", 0) == 0) return "--ts";
  return field;
}

nlohmann::ordered_json profile_json(const motion::ScurveProfile& p) {
  nlohmann::ordered_json j;
  j["duration"] = p.duration;
  j["segments"] = p.durations;
  j["v_peak"] = p.v_peak;
  j["part"] = std::string(motion::to_string(p.part));
  j["thresholds"] = {{"R1", p.segmentation.R1}, {"R2", p.segmentation.R2}, {"R3", p.segmentation.R3}};
  j["assumed_max_velocities"] = {{"v_max1", p.segmentation.v_max1},
                                 {"v_max2", p.segmentation.v_max2},
                                 {"v_max3", p.segmentation.v_max3}};
  j["shortest_distance"] = p.segmentation.shortest_distance;
  j["input"] = {{"distance", p.input.distance},
                {"vs", p.input.start_velocity},
                {"ve", p.input.end_velocity},
                {"vmax", p.input.limits.max_velocity},
                {"amax", p.input.limits.max_acceleration},
                {"jmax", p.input.limits.max_jerk}};
  return j;
}

void write_samples(const motion::ScurveProfile& p, double ts, const std::string& path) {
  const auto samples = p.sample(ts);
  std::string out = "t,j,a,v,s\n";
  out.reserve(samples.size() * 64);
  for (const auto& s : samples) fmt::format_to(std::back_inserter(out), "{},{},{},{},{}\n", s.t, s.j, s.a, s.v, s.s);
  write_output(out, path, "--samples");
}

struct ProfileOptions {
  ScurveInput input;
  double ts{0.001};
  std::string samples;
};

void run_profile(const ProfileOptions& o) {
  const auto result = motion::plan_scurve(o.input);
  if (result.status == PlanStatus::InvalidInput)
    throw UsageError{with_option(result.error, option_for_field(result.error.field)).message};
  if (result.status == PlanStatus::InfeasibleMonotone) throw CommandFailure{result.error.message};
  // T_s itself is always checked; the sample count only matters when samples are written.
  if (auto v = motion::validate_sampling(o.samples.empty() ? 0.0 : result.profile.duration, o.ts); !v.ok())
    throw UsageError{with_option(v, "--ts").message};
  if (!o.samples.empty()) write_samples(result.profile, o.ts, o.samples);
  std::cout << profile_json(result.profile).dump() << '\n';
}

// ---- profile-batch -------------------------------------------------------------------------

constexpr std::array<const char*, 7> kBatchColumns = {"p0", "pf", "v0", "vf", "vmax", "amax", "jmax"};

void run_profile_batch(const std::string& in_path, const std::string& out_path) {
  const CsvTable table = read_csv_file(in_path, "--in");
  std::array<std::size_t, 7> col{};
  for (std::size_t k = 0; k < kBatchColumns.size(); ++k) {
    const auto c = table.column(kBatchColumns[k]);
    if (!c) throw UsageError{fmt::format("--in: required column '{}' is missing (need p0,pf,v0,vf,vmax,amax,jmax)",
                                         kBatchColumns[k])};
    col[k] = *c;
  }

  std::string out;
  out.reserve((table.rows.size() + 1) * 160);
  std::string line;
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    if (i) line.push_back(',');
    append_csv_field(line, table.header[i]);
  }
  line += table.header.empty() ? "" : ",";
  line += "duration,t1,t2,t3,t4,t5,t6,t7,v_peak,part,error\n";
  out += line;

  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    line.clear();
    for (std::size_t i = 0; i < table.header.size(); ++i) {
      if (i) line.push_back(',');
      if (i < row.size()) append_csv_field(line, row[i]);
    }
    std::array<double, 7> values{};
    std::string error;
    for (std::size_t k = 0; k < 7 && error.empty(); ++k) {
      const std::string_view text = col[k] < row.size() ? std::string_view(row[col[k]]) : std::string_view();
      const auto v = parse_double(text);
      if (!v) error = fmt::format("{}: '{}' is not a number", kBatchColumns[k], text);
      else values[k] = *v;
    }
    motion::PlanResult result;
    if (error.empty()) {
      ScurveInput input;
      input.distance = values[1] - values[0];
      input.start_velocity = values[2];
      input.end_velocity = values[3];
      input.limits = {values[4], values[5], values[6]};
      if (std::isfinite(input.distance) && input.distance < 0.0)
        error = fmt::format("pf - p0 = {:g} mm is negative: the planner moves forward only (pf >= p0)",
                            input.distance);
      else {
        result = motion::plan_scurve(input);
        if (!result.ok()) error = result.error.message;
      }
    }
    if (error.empty()) {
      const auto& p = result.profile;
      fmt::format_to(std::back_inserter(line), ",{},{},{},{},{},{},{},{},{},{},\n", p.duration, p.durations[0],
                     p.durations[1], p.durations[2], p.durations[3], p.durations[4], p.durations[5],
                     p.durations[6], p.v_peak, motion::to_string(p.part));
    } else {
      line += ",,,,,,,,,,,";
      append_csv_field(line, error);
      line.push_back('\n');
    }
    out += line;
  }

  write_output(out, out_path, "--out");
}

const CommandRegistration kProfile{[](CLI::App& root) {
  auto opts = std::make_shared<ProfileOptions>();
  auto* cmd = root.add_subcommand("profile", "Plan one S-curve and print it as JSON");
  cmd->add_option("--distance", opts->input.distance, "distance L [mm]")->required();
  cmd->add_option("--vmax", opts->input.limits.max_velocity, "command velocity F [mm/s]")->required();
  cmd->add_option("--amax", opts->input.limits.max_acceleration, "max acceleration [mm/s^2]")->required();
  cmd->add_option("--jmax", opts->input.limits.max_jerk, "max jerk [mm/s^3]")->required();
  cmd->add_option("--vs", opts->input.start_velocity, "start velocity [mm/s] (default 0)");
  cmd->add_option("--ve", opts->input.end_velocity, "end velocity [mm/s] (default 0)");
  cmd->add_option("--ts", opts->ts, "sampling period [s] (default 0.001)");
  cmd->add_option("--samples", opts->samples, "write samples t,j,a,v,s to this CSV file");
  cmd->callback([opts] { run_profile(*opts); });

  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto* batch = root.add_subcommand("profile-batch", "Plan every row of a CSV file");
  batch->add_option("--in", *in, "input CSV with columns p0,pf,v0,vf,vmax,amax,jmax")->required();
  batch->add_option("--out", *out, "output CSV (default: standard output)");
  batch->callback([in, out] { run_profile_batch(*in, *out); });
}};

}  // namespace
}  // namespace pickline::cli
