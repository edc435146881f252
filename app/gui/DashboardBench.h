#pragma once
//! \file `pickline --connect SPEC --bench-dashboard SECONDS [--time-scale K] [--dashboard-shots DIR]`:
//! the figure "dashboard redraw with a live 8 ms feedback <= 16 ms p95" (issue 10, section 6).
//! The window shows the Dashboard, which starts the closed loop against SPEC's hosts and ports (a
//! live cell or pickline-robot-sim, whose feedback streams every 8 ms of its clock); once the line
//! runs, every redraw of the page during SECONDS of wall time is timed (texts, tables, trends and
//! a synchronous repaint of the whole page). Prints one JSON line: redraws, p50 / p95 / max [ms].
//! With DIR: saves the window at the middle and at the end (dashboard-1.png, dashboard-2.png).

#include <QString>

namespace pickline::gui {

class MainWindow;

//! Returns 0, 1 when the line did not start running within 30 s, 2 for a bad SPEC.
int runDashboardBench(MainWindow& window, const QString& spec, double seconds, double timeScale, const QString& shotDir);

}  // namespace pickline::gui
