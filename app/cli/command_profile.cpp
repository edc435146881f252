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
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cli_limits.hpp"
#include "cli_output.hpp"
#include "command_registry.hpp"
#include "csv_table.hpp"
#include "option_values.hpp"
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
  for (const auto& s : samples)
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{}\n", finite_text(s.t, "sample t"), finite_text(s.j, "sample j"),
                   finite_text(s.a, "sample a"), finite_text(s.v, "sample v"), finite_text(s.s, "sample s"));
  write_output(out, path, "--samples");
}

// Option texts as typed; converted by the strict parser of option_values.hpp.
struct ProfileOptions {
  std::optional<std::string> distance, vmax, amax, jmax, vs, ve, ts, samples;
};

void run_profile(const ProfileOptions& o) {
  ScurveInput input;
  input.distance = real_option("--distance", *o.distance);
  input.limits.max_velocity = real_option("--vmax", *o.vmax);
  input.limits.max_acceleration = real_option("--amax", *o.amax);
  input.limits.max_jerk = real_option("--jmax", *o.jmax);
  if (o.vs) input.start_velocity = real_option("--vs", *o.vs);
  if (o.ve) input.end_velocity = real_option("--ve", *o.ve);
  const double ts = o.ts ? real_option("--ts", *o.ts) : 0.001;
  const std::string samples = path_option("--samples", o.samples);
  const auto result = motion::plan_scurve(input);
  if (result.status == PlanStatus::InvalidInput)
    throw UsageError{with_option(result.error, option_for_field(result.error.field)).message};
  if (result.status == PlanStatus::ShorterThanDirectChange) throw CommandFailure{result.error.message};
  // T_s itself is always checked; the sample count only matters when samples are written.
  if (auto v = motion::validate_sampling(0.0, ts); !v.ok()) throw UsageError{with_option(v, "--ts").message};
  if (!samples.empty()) {
    const double rows = std::floor(result.profile.duration / ts) + 2.0;
    if (rows > static_cast<double>(limits::kMaxProfileSamples))
      throw UsageError{fmt::format("--ts: {:g} s over the {:g} s profile gives {:.0f} sample rows, more than the limit "
                                   "of {} for --samples (use --ts >= {:.3g} s)",
                                   ts, result.profile.duration, rows, limits::kMaxProfileSamples,
                                   result.profile.duration / static_cast<double>(limits::kMaxProfileSamples - 2))};
    write_samples(result.profile, ts, samples);
  }
  write_stdout(checked_dump(profile_json(result.profile)) + "\n");
}

// ---- profile-batch -------------------------------------------------------------------------

constexpr std::array<const char*, 7> kBatchColumns = {"p0", "pf", "v0", "vf", "vmax", "amax", "jmax"};

// The batch column that sets a core field ("max_velocity (F)" -> "vmax").
std::string column_for_field(const std::string& field) {
  if (field.rfind("distance", 0) == 0) return "pf - p0";
  if (field.rfind("start_velocity", 0) == 0) return "v0";
  if (field.rfind("end_velocity", 0) == 0) return "vf";
  if (field.rfind("max_velocity", 0) == 0) return "vmax";
  if (field.rfind("max_acceleration", 0) == 0) return "amax";
  if (field.rfind("max_jerk", 0) == 0) return "jmax";
  return field;
}

void run_profile_batch(const std::string& in_path, const std::string& out_path) {
  const CsvTable table = read_csv_file(in_path, "--in");
  const std::string source = "--in " + quote_value(in_path);
  std::array<std::size_t, 7> col{};
  for (std::size_t k = 0; k < kBatchColumns.size(); ++k) {
    const auto c = table.column(kBatchColumns[k]);
    if (!c) throw UsageError{fmt::format("{}: required column '{}' is missing (need p0,pf,v0,vf,vmax,amax,jmax)",
                                         source, kBatchColumns[k])};
    col[k] = *c;
  }
  refuse_output_columns(table, {"duration", "t1", "t2", "t3", "t4", "t5", "t6", "t7", "v_peak", "part", "error"},
                        source);

  std::string out;
  out.reserve((table.rows.size() + 1) * 160);
  std::string line;
  for (std::size_t i = 0; i < table.header.size(); ++i) {
    if (i) line.push_back(',');
    append_csv_field(line, table.header[i]);
  }
  line += ",duration,t1,t2,t3,t4,t5,t6,t7,v_peak,part,error\n";
  out += line;

  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const auto& row = table.rows[r];
    line.clear();
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) line.push_back(',');
      append_csv_field(line, row[i]);
    }
    std::array<double, 7> values{};
    std::string error;
    for (std::size_t k = 0; k < 7 && error.empty(); ++k) {
      const std::string_view text = row[col[k]];
      const RealParse v = csv_real(text);
      if (!v.value) error = fmt::format("{}: {} {}", kBatchColumns[k], quote_value(text), v.problem);
      else values[k] = *v.value;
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
        if (result.status == PlanStatus::InvalidInput)
          error = column_for_field(result.error.field) + ": " + result.error.message;
        else if (!result.ok())
          error = result.error.message;
      }
    }
    if (error.empty()) {
      const auto& p = result.profile;
      const std::string where = fmt::format("row {}", r + 1);
      line += "," + finite_text(p.duration, where + " duration");
      for (int k = 0; k < 7; ++k) line += "," + finite_text(p.durations[k], where + " t" + std::to_string(k + 1));
      line += "," + finite_text(p.v_peak, where + " v_peak");
      line += fmt::format(",{},\n", motion::to_string(p.part));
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
  add_text_option(cmd, "--distance", opts->distance, "distance L [mm]")->required();
  add_text_option(cmd, "--vmax", opts->vmax, "command velocity F [mm/s]")->required();
  add_text_option(cmd, "--amax", opts->amax, "max acceleration [mm/s^2]")->required();
  add_text_option(cmd, "--jmax", opts->jmax, "max jerk [mm/s^3]")->required();
  add_text_option(cmd, "--vs", opts->vs, "start velocity [mm/s] (default 0)");
  add_text_option(cmd, "--ve", opts->ve, "end velocity [mm/s] (default 0)");
  add_text_option(cmd, "--ts", opts->ts, "sampling period [s] (default 0.001)");
  add_text_option(cmd, "--samples", opts->samples, "write samples t,j,a,v,s to this CSV file");
  cmd->callback([opts] { run_profile(*opts); });

  auto in = std::make_shared<std::optional<std::string>>();
  auto out = std::make_shared<std::optional<std::string>>();
  auto* batch = root.add_subcommand("profile-batch", "Plan every row of a CSV file");
  add_text_option(batch, "--in", *in, "input CSV with columns p0,pf,v0,vf,vmax,amax,jmax")->required();
  add_text_option(batch, "--out", *out, "output CSV (default: standard output)");
  batch->callback([in, out] { run_profile_batch(in->value_or(""), path_option("--out", *out)); });
}};

}  // namespace
}  // namespace pickline::cli
