#pragma once
//! \file Headless modes of the line simulation and the 3D cell (HeadlessModes.h has the others):
//! their screenshots (`--screenshot DIR` calls saveSimulationScreenshots) and `--bench-3d N`, the
//! frame time of the 3D cell playing a line-simulation run with about 200 workpieces on the belt.

#include <QString>

namespace pickline::gui {

class MainWindow;

//! Saves simulation.png, simulation-sweep.png, cell-3d-pick-cycle.png, cell-3d-run.png (the 3D
//! ones on an OpenGL platform only) and workspace-playback.png into dir; returns the number of
//! failures (blank views, unwritable files, runs that did not finish), messages on stderr.
int saveSimulationScreenshots(MainWindow& window, const QString& dir);

//! Statistics of --bench-3d [ms]: the whole frame (frame built from the replay, handed to the
//! view, rendered and blitted, glFinish) and its parts.
struct FrameBenchStats {
  int frames{0};
  double piecesMin{0.0}, piecesMean{0.0};  //!< workpieces drawn per frame
  double p50{0.0}, p95{0.0}, p99{0.0}, max{0.0};  //!< wall time per frame
  double cpuP50{0.0}, cpuP95{0.0};                 //!< CPU time of the process per frame (all threads)
  double guiCpuP50{0.0}, guiCpuP95{0.0};           //!< CPU time of the GUI thread per frame (VTK, GL calls)
  double buildP50{0.0}, buildP95{0.0};    //!< RunPlayback::frameAt
  double renderP50{0.0}, renderP95{0.0};  //!< paintGL (VTK render + blit + glFinish)
};

//! Plays `frames` frames of a run at 1x (60 Hz steps of 1/60 s) in the 3D cell and prints the
//! percentiles; returns them (frames = 0 when the platform has no OpenGL widgets).
FrameBenchStats runCellBenchmark(MainWindow& window, int frames);

}  // namespace pickline::gui
