// pickline-cli: headless planning, prediction, simulation and benchmarks.
// Usage errors: exit status 2 and one line on stderr beginning "error:" naming the argument.
// Failures of the work itself (infeasible move, failed write, out of memory): exit status 1 and
// one "error:" line. Standard output is flushed and checked before the exit status is decided:
// output lost on a full device is a failure, never a silent exit 0.

#include "command_registry.hpp"

#include <fmt/core.h>

#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

#include "cli_output.hpp"

namespace pickline::cli {
std::vector<CommandSetup>& command_setups() {
  static std::vector<CommandSetup> setups;
  return setups;
}
}  // namespace pickline::cli

namespace {

// One line: a message never splits the "error:" line (echoed values are escaped where they are
// quoted; this is the last guard for texts from libraries).
void print_error(std::string what) {
  for (char& c : what)
    if (c == '\n' || c == '\r') c = ' ';
  fmt::print(stderr, "error: {}\n", what);
}

int finish(int status) {
  using pickline::cli::ExitCode;
  const std::string stdout_error = pickline::cli::flush_stdout_error();
  if (!stdout_error.empty() && status == static_cast<int>(ExitCode::Ok)) {
    print_error(stdout_error);
    return static_cast<int>(ExitCode::Failure);
  }
  return status;
}

#if !PICKLINE_CLI_FULL
// pickline-cli runs the commands it has; anything else (the camera commands, --help, --version,
// no command, a mistyped one) is pickline-cli-vision's, the same CLI with OpenCV (app/CMakeLists.txt).
bool runs_here(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return false;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    if (sub->get_name() == argv[1]) return true;
  return false;
}

// Replaces this process with pickline-cli-vision (same arguments, same standard streams); returns
// the exit status only when that fails.
int run_vision_cli(char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path full = (ec ? std::filesystem::path(argv[0]) : self).parent_path() / "pickline-cli-vision";
  ::execv(full.c_str(), argv);
  print_error(fmt::format("this command needs pickline-cli-vision next to pickline-cli, and '{}' cannot be run ({})",
                          full.string(), std::strerror(errno)));
  return static_cast<int>(pickline::cli::ExitCode::Failure);
}
#endif

}  // namespace

int main(int argc, char** argv) {
  using namespace pickline::cli;
  // A file-size limit (ulimit -f) must fail the write (EFBIG, reported with an "error:" line and
  // the old file kept), not kill the process with SIGXFSZ halfway through.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    CLI::App app{"pickline-cli: S-curve planning and pick prediction for conveyor sorting"};
    app.set_version_flag("--version", PICKLINE_VERSION);
    app.require_subcommand(1);
    for (const auto& setup : command_setups()) setup(app);
#if !PICKLINE_CLI_FULL
    if (!runs_here(app, argc, argv)) return run_vision_cli(argv);
#endif
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return finish(app.exit(e));
    } catch (const CLI::CallForAllHelp& e) {
      return finish(app.exit(e));
    } catch (const CLI::CallForVersion& e) {
      return finish(app.exit(e));
    } catch (const CLI::ParseError& e) {
      // CLI11's messages name the option.
      print_error(e.what());
      return finish(static_cast<int>(ExitCode::Usage));
    }
  } catch (const UsageError& e) {
    print_error(e.message);
    return finish(static_cast<int>(ExitCode::Usage));
  } catch (const CommandFailure& e) {
    print_error(e.message);
    return finish(static_cast<int>(ExitCode::Failure));
  } catch (const std::bad_alloc&) {
    print_error("out of memory (std::bad_alloc): the input asks for more memory than is available");
    return finish(static_cast<int>(ExitCode::Failure));
  } catch (const std::exception& e) {
    print_error(e.what());
    return finish(static_cast<int>(ExitCode::Failure));
  } catch (...) {
    print_error("unknown exception");
    return finish(static_cast<int>(ExitCode::Failure));
  }
  return finish(static_cast<int>(ExitCode::Ok));
}
