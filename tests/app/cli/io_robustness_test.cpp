// Input/output robustness of pickline-cli on the real binary (issue 8, section 8): failed writes
// never destroy a file and never exit 0, standard output to a full device is an error, CSV inputs
// with a BOM, ragged rows, duplicate or colliding columns, directories and oversized files are
// handled with one "error:" line naming the option (and the row), work is bounded up front, and
// an exception inside a sweep worker (out of memory) is an error naming its cause.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"

namespace pickline {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::run_cli;
using testing::temp_dir;
using testing::write_file;

const std::string kBatchHeader = "p0,pf,v0,vf,vmax,amax,jmax";

std::string batch_rows(int n) {
  std::string text = kBatchHeader + "\n";
  for (int i = 0; i < n; ++i) text += std::to_string(i) + "," + std::to_string(i + 300) + ",0,0,450,1000,15000\n";
  return text;
}

void expect_error_line(const testing::CliRun& r, int status, const std::string& needle, const std::string& what) {
  EXPECT_EQ(r.status, status) << what << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << what << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << "\n" << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << what << "\n" << r.err;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(CliOutput, StandardOutputToAFullDeviceIsAnError) {
  // Every command that prints to standard output: /dev/full accepts the open and fails the write.
  for (const std::string args :
       {"profile --distance 300 --vmax 450 --amax 1000 --jmax 15000", "predict --effector 20,-300 --workpiece -500,300",
        "simulate --count 3", "simulate --table4 --count 2", "sweep --count 2 --F 400 --amax 1000 --jmax 20000 --vc 100",
        "compare --repeats 1", "--help"}) {
    const std::string cmd = "'" + std::string(PICKLINE_CLI) + "' " + args + " >/dev/full 2>'" +
                            (temp_dir() / "full.err").string() + "'";
    const int raw = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(raw)) << args;
    EXPECT_EQ(WEXITSTATUS(raw), 1) << args;
    const std::string err = read_file(temp_dir() / "full.err");
    EXPECT_EQ(err.rfind("error:", 0), 0u) << args << "\n" << err;
    EXPECT_NE(err.find("standard output"), std::string::npos) << args << "\n" << err;
  }
  // A batch file to a full device: exit 1, and the device is written in place, not replaced.
  const auto in = temp_dir() / "full_in.csv";
  write_file(in, batch_rows(3));
  expect_error_line(run_cli("profile-batch --in " + q(in) + " --out /dev/full"), 1, "--out", "--out /dev/full");
  expect_error_line(run_cli("profile --distance 300 --vmax 450 --amax 1000 --jmax 15000 --samples /dev/full"), 1,
                    "--samples", "--samples /dev/full");
  struct stat st {};
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  // /dev/null takes everything: exit 0.
  EXPECT_EQ(run_cli("profile-batch --in " + q(in) + " --out /dev/null").status, 0);
  // The streamed trace of `simulate --trace` the same way: the device is written in place.
  expect_error_line(run_cli("simulate --count 3 --trace /dev/full"), 1, "--trace", "--trace /dev/full");
  EXPECT_EQ(run_cli("simulate --count 3 --trace /dev/null").status, 0);
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(CliOutput, AFailedTraceWriteKeepsTheOldFile) {
  // `simulate --trace` streams megabytes; a write failing midway (ulimit -f, like a full disk)
  // is exit 1 naming --trace, and the old file stays with no temporary left.
  const auto dir = temp_dir() / "trace_limit";
  fs::create_directories(dir);
  const auto t = dir / "t.csv";
  write_file(t, "old trace\n");
  const std::string cmd = "ulimit -f 64; '" + std::string(PICKLINE_CLI) + "' simulate --count 200 --trace " + q(t) +
                          " --trace-period 0.001 >/dev/null 2>'" + (dir / "err").string() + "'";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << "killed (SIGXFSZ?)";
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  const std::string err = read_file(dir / "err");
  EXPECT_EQ(err.rfind("error: --trace", 0), 0u) << err;
  EXPECT_NE(err.find("unchanged"), std::string::npos) << err;
  EXPECT_EQ(read_file(t), "old trace\n");
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_TRUE(entry.path().filename() == "t.csv" || entry.path().filename() == "err") << entry.path();
}

TEST(CliOutput, AFailedWriteKeepsTheOldFile) {
  // The reproducer: --in x.csv --out x.csv with a write that fails after a few bytes. A file-size
  // limit (ulimit -f, in 512-byte blocks for /bin/sh) makes the write fail like a full disk.
  const auto dir = temp_dir() / "inplace";
  fs::create_directories(dir);
  const auto x = dir / "x.csv";
  const std::string original = batch_rows(200);  // ~6 kB in, ~40 kB out
  write_file(x, original);
  const std::string cmd = "ulimit -f 16; '" + std::string(PICKLINE_CLI) + "' profile-batch --in " + q(x) + " --out " +
                          q(x) + " 2>'" + (dir / "err").string() + "'";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << "killed (SIGXFSZ?)";
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  const std::string err = read_file(dir / "err");
  EXPECT_EQ(err.rfind("error: --out", 0), 0u) << err;
  EXPECT_NE(err.find("unchanged"), std::string::npos) << err;
  EXPECT_EQ(read_file(x), original) << "the input was destroyed";
  for (const auto& entry : fs::directory_iterator(dir))  // no temporary left behind
    EXPECT_TRUE(entry.path().filename() == "x.csv" || entry.path().filename() == "err") << entry.path();
  // Without the limit the same command replaces the file completely.
  const auto ok = run_cli("profile-batch --in " + q(x) + " --out " + q(x));
  ASSERT_EQ(ok.status, 0) << ok.err;
  const std::string replaced = read_file(x);
  EXPECT_EQ(replaced.rfind(kBatchHeader + ",duration,", 0), 0u);
  EXPECT_EQ(std::count(replaced.begin(), replaced.end(), '\n'), 201);
}

TEST(CliOutput, AReadOnlyDirectoryIsAUsageErrorAndNothingIsWritten) {
  const auto dir = temp_dir() / "readonly";
  fs::create_directories(dir);
  const auto in = temp_dir() / "ro_in.csv";
  write_file(in, batch_rows(2));
  const auto existing = dir / "out.csv";
  write_file(existing, "old\n");
  ::chmod(in.c_str(), 0644);
  ::chmod(dir.c_str(), 0555);
  // root ignores directory permissions: run the binary as nobody then.
  const std::string as_user = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const std::string cmd = as_user + "'" + std::string(PICKLINE_CLI) + "' ";
  auto run = [&](const std::string& args) {
    const auto err = temp_dir() / "ro.err";
    const int raw = std::system((cmd + args + " >/dev/null 2>'" + err.string() + "'").c_str());
    ::chmod(err.c_str(), 0666);
    testing::CliRun r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.err = read_file(err);
    return r;
  };
  std::system(("touch '" + (temp_dir() / "ro.err").string() + "'; chmod 666 '" + (temp_dir() / "ro.err").string() + "'").c_str());
  expect_error_line(run("profile-batch --in " + q(in) + " --out " + q(dir / "new.csv")), 2, "--out", "new file");
  expect_error_line(run("profile-batch --in " + q(in) + " --out " + q(existing)), 2, "--out", "existing file");
  expect_error_line(run("profile --distance 300 --vmax 450 --amax 1000 --jmax 15000 --samples " + q(dir / "s.csv")), 2,
                    "--samples", "samples");
  expect_error_line(run("simulate --count 2 --events " + q(dir / "e.csv")), 2, "--events", "events");
  expect_error_line(run("compare --repeats 1 --out " + q(dir)), 2, "--out", "compare");
  ::chmod(dir.c_str(), 0755);
  EXPECT_EQ(read_file(existing), "old\n");
  EXPECT_FALSE(fs::exists(dir / "new.csv"));
  EXPECT_FALSE(fs::exists(dir / "s.csv"));
  EXPECT_FALSE(fs::exists(dir / "cases.csv"));
}

TEST(CliOutput, PermissionsOfAnExistingFileAreKeptAndLinksFollowed) {
  const auto dir = temp_dir() / "perm";
  fs::create_directories(dir);
  const auto in = dir / "in.csv";
  write_file(in, batch_rows(1));
  const auto target = dir / "target.csv";
  write_file(target, "old\n");
  ::chmod(target.c_str(), 0640);
  const auto link = dir / "link.csv";
  fs::create_symlink(target, link);
  ASSERT_EQ(run_cli("profile-batch --in " + q(in) + " --out " + q(link)).status, 0);
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(read_file(target).rfind(kBatchHeader, 0), 0u);
  struct stat st {};
  ASSERT_EQ(::stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
}

TEST(CliInput, CsvShapesAreCheckedAndNamed) {
  const auto dir = temp_dir() / "csv";
  fs::create_directories(dir);
  auto batch = [&](const std::string& name, const std::string& text) {
    write_file(dir / name, text);
    return run_cli("profile-batch --in " + q(dir / name));
  };
  // A UTF-8 byte order mark before the first column (spreadsheets write one) is accepted.
  const auto bom = batch("bom.csv", "\xEF\xBB\xBF" + batch_rows(1));
  ASSERT_EQ(bom.status, 0) << bom.err;
  EXPECT_EQ(bom.out.rfind(kBatchHeader + ",duration", 0), 0u) << bom.out;
  // Rows with more or fewer fields than the header name the row (line 3 is data row 2).
  expect_error_line(batch("more.csv", kBatchHeader + "\n0,300,0,0,450,1000,15000\n0,300,0,0,450,1000,15000,7\n"), 2,
                    "line 3 (data row 2) has 8 fields, the header has 7", "more fields");
  expect_error_line(batch("fewer.csv", kBatchHeader + "\n0,300,0,0,450,1000\n"), 2,
                    "line 2 (data row 1) has 6 fields", "fewer fields");
  // A quoted field with a line break counts as one row starting on its first line.
  expect_error_line(batch("quoted.csv", "note," + kBatchHeader + "\n\"a\nb\",0,300,0,0,450,1000,15000\nx,1\n"), 2,
                    "line 4 (data row 2)", "quoted newline");
  expect_error_line(batch("dup.csv", "p0,pf,v0,vf,vmax,amax,jmax,vmax\n0,300,0,0,450,1000,15000,500\n"), 2,
                    "column 'vmax' appears twice", "duplicate column");
  expect_error_line(batch("dup2.csv", "id,id," + kBatchHeader + "\n1,2,0,300,0,0,450,1000,15000\n"), 2,
                    "column 'id' appears twice", "duplicate pass-through column");
  expect_error_line(batch("collide.csv", kBatchHeader + ",duration\n0,300,0,0,450,1000,15000,1\n"), 2,
                    "'duration'", "output column in the input");
  expect_error_line(batch("empty.csv", ""), 2, "--in", "empty file");
  expect_error_line(batch("quote.csv", kBatchHeader + "\n\"0,300\n"), 2, "unterminated", "open quote");
  expect_error_line(run_cli("profile-batch --in " + q(dir)), 2, "is a directory", "directory");
  expect_error_line(run_cli("predict-batch --in " + q(dir)), 2, "is a directory", "directory");
  expect_error_line(run_cli("profile-batch --in ''"), 2, "--in", "empty name");
  expect_error_line(run_cli("profile-batch --in " + q(dir / "bom.csv") + " --out ''"), 2, "--out", "empty --out");
  // An input larger than the documented 64 MiB is refused before it is read (a sparse file).
  const auto big = dir / "big.csv";
  write_file(big, batch_rows(1));
  fs::resize_file(big, (64u << 20) + 1);
  expect_error_line(run_cli("profile-batch --in " + q(big)), 2, "more than the limit of 67108864 bytes", "big file");
  // Bad numbers in a row: that row's error names the column, the run goes on (exit 0).
  const auto rows = batch("fields.csv", kBatchHeader + "\n0x10,300,0,0,450,1000,15000\n0,300,0,0,,1000,15000\n"
                                                       "0,1e400,0,0,450,1000,15000\n0,300,0,0,450,1000,15000\n");
  ASSERT_EQ(rows.status, 0) << rows.err;
  const auto out = testing::csv_rows(rows.out);
  ASSERT_EQ(out.size(), 5u);
  EXPECT_NE(out[1].back().find("p0: '0x10' is hexadecimal"), std::string::npos) << out[1].back();
  EXPECT_NE(out[2].back().find("vmax: '' is empty"), std::string::npos) << out[2].back();
  EXPECT_NE(out[3].back().find("pf: '1e400' is out of range"), std::string::npos) << out[3].back();
  EXPECT_EQ(out[4].back(), "");
}

TEST(CliLimits, WorkIsBoundedBeforeItStarts) {
  // 101 values per list: 104 million grid points, refused at once (it used to build the grid:
  // 22 s and 4.2 GB, then the error).
  std::string list;
  for (int i = 0; i < 101; ++i) list += (i ? "," : "") + std::to_string(400 + i);
  const std::string sweep = "sweep --F " + list + " --amax " + list + " --jmax " + list + " --vc " + list;
  expect_error_line(run_cli(sweep), 2, "--F/--amax/--jmax/--vc", "grid");
  expect_error_line(run_cli("sweep --count 20000 --F 400,500,600 --amax 1000,2000,3000 --jmax 15000,30000 "
                            "--vc 100,150,200,250,300,350,390"),
                    2, "--count", "grid x count");  // 126 points x 20,000 = 2.52 million workpieces
  expect_error_line(run_cli("simulate --count 10000000"), 2, "--count", "simulate count");
  expect_error_line(run_cli("simulate --table4 --count 200000"), 2, "--count", "table4 count");
  expect_error_line(run_cli("compare --repeats 1000000000"), 2, "--repeats", "repeats");
  // --ts: 1e-7 s over a 1.18 s profile is 11.8 million rows (~700 MB of CSV): refused.
  expect_error_line(run_cli("profile --distance 300 --vmax 450 --amax 1000 --jmax 15000 --ts 1e-7 --samples " +
                            q(temp_dir() / "ts.csv")),
                    2, "--ts", "samples");
  EXPECT_FALSE(fs::exists(temp_dir() / "ts.csv"));
  // A cell that validates but whose moves would need billions of joint-check samples.
  auto cell = nlohmann::ordered_json::parse(read_file(std::string(PICKLINE_SOURCE_DIR) + "/resources/default_cell.json"));
  cell["motion"] = {{"max_velocity", 2e-3}, {"max_acceleration", 1e-3}, {"max_jerk", 1e-3}};
  cell["conveyor"]["speed"] = 1e-3;  // the lowest belt speed a cell accepts, below F
  const auto slow = temp_dir() / "slow_cell.json";
  write_file(slow, cell.dump(2));
  expect_error_line(run_cli("simulate --count 2 --cell " + q(slow)), 2, "/motion", "slow cell");
}

TEST(CliSweep, AnExceptionInAWorkerIsAnErrorNamingItsCause) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: ulimit -v cannot be used";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: ulimit -v cannot be used";
#endif
#endif
  // A grid point of 1,000,000 workpieces allocates ~200 MB when its simulation starts; 120 MB of
  // address space above what the program needs to start makes that fail inside both worker
  // threads at once (an exception escaping a std::thread used to call std::terminate: exit 134).
  // The start-up need (shared libraries: Qt) is found by bisection on `sweep --help` (the same
  // executable: `--help` alone would be pickline-cli-vision, with OpenCV).
  auto starts_within = [](long kb) {
    const std::string probe = "ulimit -v " + std::to_string(kb) + "; '" + std::string(PICKLINE_CLI) +
                              "' sweep --help >/dev/null 2>&1";
    const int r = std::system(probe.c_str());
    return WIFEXITED(r) && WEXITSTATUS(r) == 0;
  };
  long lo = 16 * 1024, hi = 4 * 1024 * 1024;  // [kB]: fails at lo, starts at hi
  ASSERT_TRUE(starts_within(hi)) << "pickline-cli sweep --help needs more than 4 GB of address space";
  while (hi - lo > 4096) {
    const long mid = (lo + hi) / 2;
    (starts_within(mid) ? hi : lo) = mid;
  }
  const long limit_kb = hi + 120 * 1024;
  const std::string cmd = "ulimit -v " + std::to_string(limit_kb) + "; '" + std::string(PICKLINE_CLI) +
                          "' sweep --count 1000000 --F 400,500 --amax 1000 --jmax 20000 --vc 100 --threads 2 "
                          ">/dev/null 2>'" + (temp_dir() / "oom.err").string() + "'";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw)) << "killed by a signal";
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  const std::string err = read_file(temp_dir() / "oom.err");
  EXPECT_EQ(err.rfind("error:", 0), 0u) << err;
  EXPECT_NE(err.find("out of memory"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace pickline
