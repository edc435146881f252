#pragma once
// The issue-10 options of `run` (--history, --record, --shift-pattern) and the hooks they make.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "closed_loop_run.hpp"
#include "run_hooks.hpp"

namespace pickline::cli {

struct RecordOptions {
  std::string history;       //!< --history FILE (SQLite)
  std::string record;        //!< --record FILE (recording)
  std::string shiftPattern;  //!< --shift-pattern "06:00,14:00,22:00" (stored in the history file)
};

//! Adds --history, --record and --shift-pattern to `cmd`.
void addRecordOptions(CLI::App* cmd, RecordOptions& options);

//! The hooks of those options for a live run of `config` (nullptr when none is given). Throws
//! UsageError for a file that cannot be written. Call with a QCoreApplication in place.
[[nodiscard]] std::shared_ptr<RunHooks> makeRunHooks(const RecordOptions& options, const RunConfig& config,
                                                     const std::string& cellName);

}  // namespace pickline::cli
