#pragma once
//! \file `pickline --connect SPEC --live-cpu SECONDS`: the figure "the GUI with a live 8 ms stream
//! uses <= 25 % of one core" (issue 9, section 7). The window is shown, every source connects
//! (robot, encoder, detections; SPEC overrides the panel's settings, LiveSettings::applySpec), the
//! robot is enabled and keeps executing Jump moves back and forth between two cell points (so the
//! pose moves and the live speed is drawn), and the process CPU time (/proc/self/stat utime +
//! stime: every thread, the link thread included) is measured over SECONDS with the workspace
//! view shown, then SECONDS with the profile plots shown. Prints one JSON line.

#include <QString>

namespace pickline::gui {

class MainWindow;

//! CPU time of this process so far [s] (/proc/self/stat utime + stime).
[[nodiscard]] double processCpuSeconds();

//! Runs the measurement; returns 0, 1 when the robot did not connect or no move ran, 2 for a bad SPEC.
//! `shotDir` not empty: saves the whole window after each view as shotDir/live-workspace.png and
//! shotDir/live-profiles.png (the connected GUI, for the docs).
int runLiveCpuBench(MainWindow& window, const QString& spec, double seconds, const QString& shotDir = {});

}  // namespace pickline::gui
