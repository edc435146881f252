// pickline-cli and pickline-cli-vision (app/CMakeLists.txt): the planning executable links no
// OpenCV, runs its own commands, and hands the camera commands, --help, --version and unknown
// commands to pickline-cli-vision beside it; without that file it says so (exit 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli_runner.hpp"

namespace pickline {
namespace {

namespace fs = std::filesystem;
using testing::run_cli;

// The NEEDED entries of an ELF file, read with binutils' readelf (independent of the build).
std::string needed_libraries(const std::string& exe) {
  std::string out;
  FILE* p = ::popen(("readelf -d '" + exe + "' 2>/dev/null").c_str(), "r");
  if (!p) return out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p))
    if (std::string(buf).find("(NEEDED)") != std::string::npos) out += buf;
  ::pclose(p);
  return out;
}

TEST(CliExecutables, ThePlanningExecutableLinksNoOpenCvTheVisionOneDoes) {
  const std::string light = needed_libraries(PICKLINE_CLI);
  ASSERT_NE(light.find("libQt6Core"), std::string::npos) << "readelf found nothing:\n" << light;
  EXPECT_EQ(light.find("opencv"), std::string::npos) << light;
  EXPECT_EQ(light.find("aravis"), std::string::npos) << light;
  const std::string full = needed_libraries((fs::path(PICKLINE_CLI).parent_path() / "pickline-cli-vision").string());
  EXPECT_NE(full.find("libopencv_imgproc"), std::string::npos) << full;
}

TEST(CliExecutables, OneCommandLineForEveryCommand) {
  // Help lists the planning and the camera commands; --version; a camera command's usage error.
  auto r = run_cli("--help");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"profile", "predict", "simulate", "run", "replay", "detect", "track", "simulate-vision"})
    EXPECT_NE(r.out.find(std::string("  ") + name + " "), std::string::npos) << name << "\n" << r.out;
  r = run_cli("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, std::string(PICKLINE_VERSION_TEXT) + "\n");
  r = run_cli("detect");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << r.err;
  r = run_cli("no-such-command");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("error:", 0), 0u) << r.err;
  // A planning command prints the same from both executables.
  const std::string args = " profile --distance 300 --vmax 450 --amax 1000 --jmax 15000";
  const auto a = run_cli(args);
  const auto vision = (fs::path(PICKLINE_CLI).parent_path() / "pickline-cli-vision").string();
  const std::string out = (testing::temp_dir() / "vision-profile.out").string();
  ASSERT_EQ(std::system(("'" + vision + "'" + args + " >'" + out + "'").c_str()), 0);
  EXPECT_EQ(a.status, 0);
  EXPECT_EQ(a.out, testing::read_file(out));
}

TEST(CliExecutables, WithoutTheVisionExecutableACameraCommandSaysWhatIsMissing) {
  const auto dir = testing::temp_dir() / "alone";
  fs::create_directories(dir);
  const auto copy = dir / "pickline-cli";
  fs::copy_file(PICKLINE_CLI, copy, fs::copy_options::overwrite_existing);
  const std::string err = (dir / "err").string();
  const int raw = std::system(("'" + copy.string() + "' detect --image x.png 2>'" + err + "'").c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  const std::string text = testing::read_file(err);
  EXPECT_EQ(text.rfind("error:", 0), 0u) << text;
  EXPECT_NE(text.find("pickline-cli-vision"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  // Its own commands still run.
  EXPECT_EQ(std::system(("'" + copy.string() + "' profile --distance 10 --vmax 450 --amax 1000 --jmax 15000 >/dev/null").c_str()), 0);
}

}  // namespace
}  // namespace pickline
