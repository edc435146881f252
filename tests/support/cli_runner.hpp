#pragma once
// Runs the real pickline-cli binary (PICKLINE_CLI) and captures exit status, stdout and stderr.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace pickline::testing {

struct CliRun {
  int status{-1};
  std::string out;
  std::string err;
};

inline std::filesystem::path temp_dir() {
  static const std::filesystem::path dir = [] {
    std::random_device rd;
    auto d = std::filesystem::temp_directory_path() / ("pickline-cli-test-" + std::to_string(rd()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

//! Test-side CSV reader (quotes supported), independent of the CLI's own CSV code.
inline std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string field;
  bool q = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (q) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') field += '"', ++i;
      else if (c == '"') q = false;
      else field += c;
    } else if (c == '"') q = true;
    else if (c == ',') rows.back().push_back(field), field.clear();
    else if (c == '\n') rows.back().push_back(field), field.clear(), rows.emplace_back();
    else if (c != '\r') field += c;
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

//! Runs `PICKLINE_CLI args` through the shell; args must be shell-quoted by the caller.
inline CliRun run_cli(const std::string& args) {
  static int counter = 0;
  const auto base = temp_dir() / ("run" + std::to_string(++counter));
  const std::string out_path = base.string() + ".out";
  const std::string err_path = base.string() + ".err";
  const std::string cmd = std::string("'") + PICKLINE_CLI + "' " + args + " >'" + out_path + "' 2>'" + err_path + "' </dev/null";
  const int raw = std::system(cmd.c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = read_file(out_path);
  r.err = read_file(err_path);
  return r;
}

}  // namespace pickline::testing
