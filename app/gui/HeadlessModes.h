#pragma once
//! \file The window's non-interactive modes: `--screenshot DIR` (one PNG per main view, blank
//! views are an error) and `--bench-redraw` (parameter change -> redrawn plots, timed).

#include <QImage>
#include <QSize>
#include <QString>

#include <vector>

class QWidget;

namespace pickline::gui {

class MainWindow;

//! Why an image counts as blank: fewer than `minColors` distinct colours, or less than
//! `minFraction` of its pixels differ from the most common colour. Empty when it is not blank.
[[nodiscard]] QString blankReason(const QImage& image, int minColors = 8, double minFraction = 0.01);

//! The window as shown, with the 3D views (CellView3D, DoorPathView3D) painted in from their
//! grabFramebuffer(): they are native OpenGL windows, which QWidget::grab() leaves empty.
[[nodiscard]] QImage grabWindow(QWidget& window);

//! Saves DIR/<view>.png for every main view (and the door-path mode of the profiles). Returns 0,
//! or 1 with a message on stderr when a view renders blank or a file cannot be written.
int runScreenshots(MainWindow& window, const QString& dir, QSize size = QSize(1280, 720));

//! Statistics of one benchmark run [ms] (iterations = parameter changes or live packets).
struct RedrawStats {
  int iterations{0};
  std::size_t samples{0};  //!< samples per plotted profile
  double profileSeconds{0.0};
  double median{0.0};
  double p95{0.0};
  double max{0.0};
  double mean{0.0};
  double planMedian{0.0};    //!< share spent in the model (plan + sample + predictions)
  double cpuMedian{0.0};     //!< CPU time of the GUI thread per change (not disturbed by other load)
  double cpuP95{0.0};
  double updateMedian{0.0};  //!< up to the new series being set (before painting)
};

//! Times `iterations` parameter changes from the panel to painted plots for a 3 s profile
//! sampled at 1 ms, and prints the figures.
RedrawStats runRedrawBenchmark(MainWindow& window, int iterations);

//! Times `packets` live samples (an 8 ms feedback of the executed speed over the planned 3 s
//! profile, 10 s window) from appendLiveSample() to the repainted velocity plot (the chart a
//! packet changes), and prints the figures.
RedrawStats runLiveBenchmark(MainWindow& window, int packets);

}  // namespace pickline::gui
