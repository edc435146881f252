#pragma once
// The app tests' main window: no QSettings (a test never reads or writes the user's settings),
// at a given size (the tests that check layouts at a screen size resize it themselves).
#include <QSize>
#include <memory>

#include "MainWindow.h"

namespace pickline::testing {

inline std::unique_ptr<gui::MainWindow> makeMainWindow(QSize size = QSize(1400, 900)) {
  gui::MainWindow::Options o;
  o.useSettings = false;
  auto w = std::make_unique<gui::MainWindow>(o);
  w->resize(size);
  return w;
}

}  // namespace pickline::testing
