// `sweep --shard K/N --out part_K.csv` + `sweep-merge part_*.csv --out all.csv` on the real binary
// (issue 12 section 5): for N = 1..4 (and more shards than rows) the merged file is byte-identical
// to one `sweep --out` (compared with cmp), whatever order the parts are given in; bad shard
// specs, missing / duplicate / overlapping / cut parts and parts of another sweep are clear errors
// naming the flag or the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace pickline {
namespace {

using testing::read_file;
using testing::run_cli;
using testing::temp_dir;
using testing::write_file;

const std::string kSweep = "sweep --count 20 --F 400,500,600 --amax 1000,2000 --jmax 15000 --vc 100,150 --threads 2";

std::string path(const std::string& name) { return (temp_dir() / name).string(); }

void expect_error(const testing::CliRun& r, int status, const std::vector<std::string>& names, const std::string& what) {
  EXPECT_EQ(r.status, status) << what << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << what << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const auto& n : names) EXPECT_NE(r.err.find(n), std::string::npos) << what << ": '" << n << "' not in " << r.err;
}

bool files_equal_by_cmp(const std::string& a, const std::string& b) {
  return std::system(("cmp -s '" + a + "' '" + b + "'").c_str()) == 0;
}

// Writes the N parts of kSweep (+ extra options), returns their paths in shard order.
std::vector<std::string> write_parts(const std::string& tag, int n, const std::string& extra = "") {
  std::vector<std::string> parts;
  for (int k = 1; k <= n; ++k) {
    parts.push_back(path(tag + "_part_" + std::to_string(k) + "of" + std::to_string(n) + ".csv"));
    const auto r = run_cli(kSweep + extra + " --shard " + std::to_string(k) + "/" + std::to_string(n) + " --out " + parts.back());
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
  }
  return parts;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += " '" + x + "'";
  return s;
}

TEST(CliSweepShard, MergedShardsAreByteIdenticalToOneRun) {
  const std::string single = path("single.csv");
  ASSERT_EQ(run_cli(kSweep + " --out " + single).status, 0);
  const std::string whole = read_file(single);
  // 3 x 2 x 1 x 2 = 12 rows below the header.
  ASSERT_EQ(std::count(whole.begin(), whole.end(), '\n'), 13);
  for (int n : {1, 2, 3, 4, 13}) {  // 13 shards of 12 rows: one shard is empty
    std::vector<std::string> parts = write_parts("s", n);
    // Any order: reversed, and rotated by one.
    std::vector<std::string> order = parts;
    std::reverse(order.begin(), order.end());
    if (order.size() > 2) std::rotate(order.begin(), order.begin() + 1, order.end());
    const std::string merged = path("merged_" + std::to_string(n) + ".csv");
    const auto r = run_cli("sweep-merge" + joined(order) + " --out " + merged);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(files_equal_by_cmp(single, merged)) << n << " shards";
    EXPECT_EQ(read_file(merged), whole);
    // Standard output works too.
    const auto to_stdout = run_cli("sweep-merge" + joined(parts));
    EXPECT_EQ(to_stdout.out, whole);
  }
}

TEST(CliSweepShard, ThePartsSplitTheRowsContiguouslyAndCarryTheirFingerprint) {
  const auto parts = write_parts("split", 3);
  const std::string single = read_file([] {
    const std::string p = path("single_split.csv");
    run_cli(kSweep + " --out " + p);
    return p;
  }());
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < single.size();) {
    const auto e = single.find('\n', at);
    lines.push_back(single.substr(at, e + 1 - at));
    at = e + 1;
  }
  // Shard k of 3 of 12 rows: rows [4(k-1), 4k) (floor((k-1) 12 / 3) ...), after its 2 header lines.
  std::string fp;
  for (int k = 1; k <= 3; ++k) {
    const std::string t = read_file(parts[k - 1]);
    const auto first_line = t.substr(0, t.find('\n'));
    EXPECT_NE(first_line.find("command=sweep"), std::string::npos) << first_line;
    EXPECT_NE(first_line.find("shard=" + std::to_string(k) + "/3"), std::string::npos) << first_line;
    const auto f = first_line.substr(first_line.find("fingerprint=") + 12, 16);
    if (k == 1) fp = f;
    EXPECT_EQ(f, fp);
    std::string expected = first_line + "\n" + lines[0];
    for (int i = 4 * (k - 1); i < 4 * k; ++i) expected += lines[1 + i];
    EXPECT_EQ(t, expected) << k;
  }
}

TEST(CliSweepShard, BadShardSpecsNameTheFlag) {
  for (const char* spec : {"0/3", "4/3", "a/b", "3", "1/0", "1/", "/2", "01/2", "1/10001", "-1/2", "1/2/3"}) {
    expect_error(run_cli(kSweep + " --shard '" + spec + "' --out " + path("bad.csv")), 2, {"--shard", "K/N"}, spec);
  }
  expect_error(run_cli(kSweep + " --shard 1/2"), 2, {"--shard", "--out"}, "no --out");
}

TEST(CliSweepShard, IncompleteOrForeignSetsAreRefusedNamingTheFile) {
  const auto parts = write_parts("err", 4);
  // Missing shard 3.
  expect_error(run_cli("sweep-merge '" + parts[0] + "' '" + parts[1] + "' '" + parts[3] + "' --out " + path("m.csv")), 2,
               {"missing", "3/4"}, "missing");
  // A part given twice.
  expect_error(run_cli("sweep-merge" + joined(parts) + " '" + parts[1] + "' --out " + path("m.csv")), 2,
               {parts[1], "given twice"}, "duplicate");
  // A part of another sweep (other --count): named, with the other file.
  const auto other = write_parts("other", 4, " --seed 7");
  expect_error(run_cli("sweep-merge '" + parts[0] + "' '" + parts[1] + "' '" + other[2] + "' '" + parts[3] + "'"), 2,
               {other[2], "different run"}, "foreign");
  // Parts of a 2-way split mixed with a 4-way split.
  const auto two = write_parts("two", 2);
  expect_error(run_cli("sweep-merge '" + parts[0] + "' '" + two[1] + "'"), 2, {two[1], "shard 2/2"}, "mixed N");
  // An edited part that claims other rows (overlap with its neighbour).
  std::string t = read_file(parts[1]);
  const auto at = t.find("first=3");
  ASSERT_NE(at, std::string::npos) << t.substr(0, 200);
  t.replace(at, 7, "first=2");
  write_file(path("overlap.csv"), t);
  expect_error(run_cli("sweep-merge '" + parts[0] + "' '" + path("overlap.csv") + "' '" + parts[2] + "' '" + parts[3] + "'"),
               2, {"overlap.csv", "overlapping"}, "overlap");
  // A part cut short (its last row removed).
  std::string cut = read_file(parts[2]);
  cut.erase(cut.rfind('\n', cut.size() - 2) + 1);
  write_file(path("cut.csv"), cut);
  expect_error(run_cli("sweep-merge '" + parts[0] + "' '" + parts[1] + "' '" + path("cut.csv") + "' '" + parts[3] + "'"), 2,
               {"cut.csv", "cut short"}, "cut");
  // A whole sweep output is no part; a missing file is named.
  const std::string plain = path("plain.csv");
  ASSERT_EQ(run_cli(kSweep + " --out " + plain).status, 0);
  expect_error(run_cli("sweep-merge '" + plain + "'"), 2, {"plain.csv", "not a part file"}, "plain");
  expect_error(run_cli("sweep-merge '" + path("nope.csv") + "'"), 2, {"nope.csv"}, "missing file");
  // No file at all: CLI11's own message (exit 2 would be CLI11's; it names the positional).
  const auto none = run_cli("sweep-merge");
  EXPECT_NE(none.status, 0);
  EXPECT_NE(none.err.find("parts"), std::string::npos) << none.err;
}

}  // namespace
}  // namespace pickline
