#include "ComparisonRunner.h"

#include <QFile>
#include <QFutureWatcher>
#include <QtConcurrent/QtConcurrentRun>

#ifndef PICKLINE_RESOURCE_DIR
#define PICKLINE_RESOURCE_DIR ""
#endif

namespace pickline::gui {

namespace {

//! The comparison layout: the copy compiled into the resources, else the source tree's file.
pick::LayoutLoadResult loadLayout() {
  QFile qrc(QStringLiteral(":/pickline/comparison_layout.json"));
  if (qrc.open(QIODevice::ReadOnly)) return pick::parse_comparison_layout(qrc.readAll().toStdString());
  return pick::load_comparison_layout(std::string(PICKLINE_RESOURCE_DIR) + "/comparison_layout.json");
}

}  // namespace

ComparisonRunner::ComparisonRunner(QObject* parent)
    : QObject(parent), m_watcher(new QFutureWatcher<pick::ComparisonReport>(this)) {
  const auto loaded = loadLayout();
  if (loaded.ok()) {
    m_layout = loaded.layout;
    m_hasLayout = true;
  } else {
    m_layoutError = QString::fromStdString(loaded.error.message);
  }
  connect(m_watcher, &QFutureWatcher<pick::ComparisonReport>::finished, this, [this] {
    m_running = false;
    m_report = m_watcher->result();
    emit finished(m_report);
  });
}

ComparisonRunner::~ComparisonRunner() {
  if (m_watcher->isRunning()) m_watcher->waitForFinished();
}

std::size_t ComparisonRunner::caseCount() const {
  return m_layout.sets.size() * m_layout.place_points.size() * m_layout.workpieces.size();
}

bool ComparisonRunner::start() {
  if (m_running || !m_hasLayout) return false;
  m_running = true;
  const pick::ComparisonLayout layout = m_layout;
  m_watcher->setFuture(QtConcurrent::run([layout] {
    pick::ComparisonOptions opts;
    opts.timing_repeats = 5;
    return pick::run_comparison(layout, opts);
  }));
  return true;
}

}  // namespace pickline::gui
