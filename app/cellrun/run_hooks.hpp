#pragma once
// Hooks of `pickline-cli run` for issue 10 (history, record, replay): the closed loop calls them
// at a few well-defined points (marked "issue 10 hook" in closed_loop_run.cpp) and knows nothing
// else about them. docs/history.md, docs/recording.md.
#include <QTimer>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "run_control.hpp"

namespace pickline::comms {
class LinkManager;
}

namespace pickline::cellrun {

struct RunOutcome;

class RunHooks {
 public:
  virtual ~RunHooks() = default;
  //! Before any session exists: the manager has no link yet (a recorder watches linkAdded, a
  //! replay installs its link factory).
  virtual void attach(comms::LinkManager& manager) { (void)manager; }
  //! One of the loop's timers (0: the 1 ms tick, 1: the send timer), before the loop connects it.
  virtual void watchTimer(int id, QTimer& timer) {
    (void)id;
    (void)timer;
  }
  //! Replay: the hooks run the loop (drive()) instead of QCoreApplication::exec().
  [[nodiscard]] virtual bool drivesLoop() const { return false; }
  //! Runs the loop; `fire(id)` does what timer `id`'s timeout does. Returns at the end of the input.
  virtual void drive(const std::function<void(int)>& fire) { (void)fire; }
  //! The tick's look at a pending SIGINT/SIGTERM: returns the signal the loop acts on.
  virtual int stopSignal(int live) { return live; }
  //! The tick's operator requests (RunConfig::control, taken from the mailbox; empty without
  //! one): a recorder writes them, a replay replaces them by the recorded ones (docs/recording.md).
  virtual void requests(std::vector<RunRequest>& taken) { (void)taken; }
  //! Every event line of the run (the --events JSON text) and the loop's wall clock [s].
  virtual void event(const std::string& json, double wallS) {
    (void)json;
    (void)wallS;
  }
  //! The run ended: its summary and exit code are final.
  virtual void finished(const RunOutcome& outcome) { (void)outcome; }
  //! The loop's state, every RunConfig::statusPeriodMs of wall time (and once at the end).
  virtual void status(const RunStatus& status) { (void)status; }
};

//! Several hooks in order (the first that drives the loop drives it).
class RunHookList : public RunHooks {
 public:
  void add(std::shared_ptr<RunHooks> hooks) { m_hooks.push_back(std::move(hooks)); }
  void attach(comms::LinkManager& m) override {
    for (auto& h : m_hooks) h->attach(m);
  }
  void watchTimer(int id, QTimer& t) override {
    for (auto& h : m_hooks) h->watchTimer(id, t);
  }
  [[nodiscard]] bool drivesLoop() const override {
    for (const auto& h : m_hooks)
      if (h->drivesLoop()) return true;
    return false;
  }
  void drive(const std::function<void(int)>& fire) override {
    for (auto& h : m_hooks)
      if (h->drivesLoop()) return h->drive(fire);
  }
  int stopSignal(int live) override {
    int s = live;
    for (auto& h : m_hooks) s = h->stopSignal(s);
    return s;
  }
  void requests(std::vector<RunRequest>& taken) override {
    for (auto& h : m_hooks) h->requests(taken);
  }
  void event(const std::string& json, double wallS) override {
    for (auto& h : m_hooks) h->event(json, wallS);
  }
  void finished(const RunOutcome& o) override {
    for (auto& h : m_hooks) h->finished(o);
  }
  void status(const RunStatus& s) override {
    for (auto& h : m_hooks) h->status(s);
  }

 private:
  std::vector<std::shared_ptr<RunHooks>> m_hooks;
};

}  // namespace pickline::cellrun

namespace pickline::cli {  // the CLI's names for them (the loop lived in app/cli before issue 10)
using cellrun::RunHookList;
using cellrun::RunHooks;
}  // namespace pickline::cli
