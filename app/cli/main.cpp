// pickline-cli: headless planning, prediction, simulation and benchmarks.
// Usage errors: exit status 2 and one line on stderr beginning "error:" naming the argument.

#include "command_registry.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <exception>

namespace pickline::cli {
std::vector<CommandSetup>& command_setups() {
  static std::vector<CommandSetup> setups;
  return setups;
}
}  // namespace pickline::cli

int main(int argc, char** argv) {
  using namespace pickline::cli;
  CLI::App app{"pickline-cli: S-curve planning and pick prediction for conveyor sorting"};
  app.set_version_flag("--version", PICKLINE_VERSION);
  app.require_subcommand(1);
  for (const auto& setup : command_setups()) setup(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, "error:" first, naming the argument (CLI11's messages name the option).
    std::string what = e.what();
    for (char& c : what)
      if (c == '\n') c = ' ';
    fmt::print(stderr, "error: {}\n", what);
    return static_cast<int>(ExitCode::Usage);
  } catch (const UsageError& e) {
    fmt::print(stderr, "error: {}\n", e.message);
    return static_cast<int>(ExitCode::Usage);
  } catch (const CommandFailure& e) {
    fmt::print(stderr, "error: {}\n", e.message);
    return static_cast<int>(ExitCode::Failure);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return static_cast<int>(ExitCode::Failure);
  }
  return static_cast<int>(ExitCode::Ok);
}
