// pickline::write_file_atomic (core/common): the target holds the old bytes or the complete new
// ones, never a fragment (issue 8, section 8: a failed write destroyed the input of
// `profile-batch --in x.csv --out x.csv`).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "pickline/common/atomic_file.hpp"

namespace pickline {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pickline-atomic-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, WritesNewAndReplacesExistingFiles) {
  const fs::path dir = fresh_dir("basic");
  const fs::path f = dir / "out.csv";
  ASSERT_TRUE(write_file_atomic(f, "first\n").ok());
  EXPECT_EQ(slurp(f), "first\n");
  const mode_t mask = ::umask(0);
  ::umask(mask);
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0666u & ~mask);  // like a file created by open(0666)
  ::chmod(f.c_str(), 0600);
  std::string big(3'000'000, 'x');
  ASSERT_TRUE(write_file_atomic(f, big).ok());
  EXPECT_EQ(slurp(f), big);
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);  // an existing file keeps its permissions
  EXPECT_EQ(entries(dir), 1u);          // no temporary left
  ASSERT_TRUE(write_file_atomic(f, "").ok());
  EXPECT_EQ(slurp(f), "");
}

TEST(AtomicFile, RefusesDirectoriesAndMissingOrReadOnlyDirectories) {
  const fs::path dir = fresh_dir("refuse");
  auto r = write_file_atomic(dir, "x");
  EXPECT_EQ(r.status, WriteStatus::CannotCreate);
  EXPECT_NE(r.message.find("is a directory"), std::string::npos) << r.message;
  r = write_file_atomic(dir / "missing" / "x.csv", "x");
  EXPECT_EQ(r.status, WriteStatus::CannotCreate);
  EXPECT_NE(r.message.find("No such file or directory"), std::string::npos) << r.message;
  EXPECT_EQ(write_file_atomic("", "x").status, WriteStatus::CannotCreate);
  if (::geteuid() != 0) {  // root ignores directory permissions (the CLI test drops to nobody)
    ::chmod(dir.c_str(), 0555);
    r = write_file_atomic(dir / "x.csv", "x");
    ::chmod(dir.c_str(), 0755);
    EXPECT_EQ(r.status, WriteStatus::CannotCreate);
    EXPECT_NE(r.message.find("Permission denied"), std::string::npos) << r.message;
  }
}

TEST(AtomicFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  // A file-size limit makes write(2) fail with EFBIG after 64 kB, like a full disk. Done in a
  // child process so the limit does not touch the test runner.
  const fs::path dir = fresh_dir("efbig");
  const fs::path f = dir / "x.csv";
  const std::string old_text = "p0,pf\n0,1\n";
  std::ofstream(f, std::ios::binary) << old_text;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{64 * 1024, 64 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    const WriteResult res = write_file_atomic(f, std::string(1'000'000, 'y'));
    const bool right = res.status == WriteStatus::WriteFailed && res.message.find("unchanged") != std::string::npos &&
                       res.message.find("File too large") != std::string::npos;
    ::_exit(right ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the write did not report WriteFailed with the reason";
  EXPECT_EQ(slurp(f), old_text);
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, DevicesAreWrittenInPlaceWithErrorsReported) {
  EXPECT_TRUE(write_file_atomic("/dev/null", "anything").ok());
  const WriteResult full = write_file_atomic("/dev/full", "x");
  EXPECT_EQ(full.status, WriteStatus::WriteFailed);
  EXPECT_NE(full.message.find("No space left on device"), std::string::npos) << full.message;
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));  // never replaced by a regular file
}

TEST(AtomicFileWriter, StreamsAndReplacesOnlyOnCommit) {
  const fs::path dir = fresh_dir("stream");
  const fs::path f = dir / "trace.csv";
  std::ofstream(f, std::ios::binary) << "old\n";
  std::string expected;
  {
    AtomicFileWriter out(f);
    ASSERT_TRUE(out.status().ok()) << out.status().message;
    for (int i = 0; i < 1000; ++i) {
      const std::string row = std::to_string(i) + ",x\n";
      expected += row;
      ASSERT_TRUE(out.write(row));
    }
    EXPECT_EQ(slurp(f), "old\n");  // nothing visible before the commit
    EXPECT_EQ(entries(dir), 2u);    // the target and one temporary
    ASSERT_TRUE(out.commit().ok());
    EXPECT_FALSE(out.write("late"));  // committed: no more writes
  }
  EXPECT_EQ(slurp(f), expected);
  EXPECT_EQ(entries(dir), 1u);
  {
    AtomicFileWriter abandoned(f);  // e.g. an exception while the trace is written
    ASSERT_TRUE(abandoned.write("fragment"));
  }
  EXPECT_EQ(slurp(f), expected);
  EXPECT_EQ(entries(dir), 1u);  // the temporary is removed
  AtomicFileWriter bad(dir / "missing" / "x.csv");
  EXPECT_EQ(bad.status().status, WriteStatus::CannotCreate);
  EXPECT_FALSE(bad.write("x"));
  EXPECT_EQ(bad.commit().status, WriteStatus::CannotCreate);
}

TEST(AtomicFileWriter, AFailedStreamedWriteKeepsTheOldFile) {
  const fs::path dir = fresh_dir("stream_efbig");
  const fs::path f = dir / "x.csv";
  std::ofstream(f, std::ios::binary) << "keep\n";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{64 * 1024, 64 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    bool right = false;
    {
      AtomicFileWriter out(f);
      bool failed = false;
      for (int i = 0; i < 100 && !failed; ++i) failed = !out.write(std::string(10'000, 'y'));
      right = failed && out.status().status == WriteStatus::WriteFailed &&
              out.commit().status == WriteStatus::WriteFailed;
    }  // the destructor removes the temporary (_exit would skip it)
    ::_exit(right ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the streamed write did not fail as WriteFailed";
  EXPECT_EQ(slurp(f), "keep\n");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, FollowsSymbolicLinks) {
  const fs::path dir = fresh_dir("link");
  const fs::path target = dir / "target.txt";
  std::ofstream(target) << "old";
  fs::create_symlink(target, dir / "link.txt");
  ASSERT_TRUE(write_file_atomic(dir / "link.txt", "new").ok());
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(slurp(target), "new");
}

}  // namespace
}  // namespace pickline
