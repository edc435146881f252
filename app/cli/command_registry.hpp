#pragma once
// Sub-command registry of pickline-cli. Each command_*.cpp defines one static
// `CommandRegistration` that adds its sub-command to the CLI11 app; main.cpp runs them all.
// This keeps each command in its own file and main.cpp free of a list to edit.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace pickline::cli {

//! Exit codes of pickline-cli (documented in README, scripts rely on them).
enum class ExitCode : int { Ok = 0, Failure = 1, Usage = 2 };

//! Thrown by a command for bad usage detected after parsing (a bad value, an unreadable file):
//! main() prints "error: <message>" on stderr and exits with ExitCode::Usage.
struct UsageError {
  std::string message;
};

//! Thrown by a command when the work itself fails (exit 1): main() prints "error: <message>".
struct CommandFailure {
  std::string message;
};

using CommandSetup = std::function<void(CLI::App& root)>;

std::vector<CommandSetup>& command_setups();

//! Registers a sub-command at static-initialisation time.
struct CommandRegistration {
  explicit CommandRegistration(CommandSetup setup) { command_setups().push_back(std::move(setup)); }
};

}  // namespace pickline::cli
