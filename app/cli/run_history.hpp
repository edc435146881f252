#pragma once
// `run --history FILE` (and `replay --history FILE`): the run's events become history rows
// (docs/history.md). Every row is derived from the event stream of the loop (the --events
// lines) and the loop's clock, so a replay of a recording writes the same rows as the run did.
#include <memory>
#include <string>

#include "History.h"
#include "run_hooks.hpp"
#include "run_journal.hpp"

namespace pickline::cli {

class HistoryHooks : public RunHooks {
 public:
  //! `run`: the runs row to write (uuid, source, cell, recording); `anchor` maps the loop's
  //! clock to UTC. `progress`: one stderr line per committed batch.
  HistoryHooks(QString path, history::RunRow run, RunAnchor anchor, bool progress);
  ~HistoryHooks() override;
  //! Opens (migrates) the file and queues the run; false with `error`.
  bool start(const std::optional<history::ShiftPattern>& pattern, std::string* error);
  void event(const std::string& json, double wallS) override;
  void finished(const RunOutcome& outcome) override;
  //! Commits what is queued (also done by finished()).
  void stop();

 private:
  [[nodiscard]] double utc(double wallS) const { return m_anchor.utc + (wallS - m_anchor.wall); }
  void link(double utc, const char* link, const char* event, const QString& detail);
  QString m_path;
  history::RunRow m_run;
  RunAnchor m_anchor;
  bool m_progress;
  std::unique_ptr<history::HistoryWriter> m_writer;
  int m_links{-1};
  double m_lastWall{0.0};
};

}  // namespace pickline::cli
