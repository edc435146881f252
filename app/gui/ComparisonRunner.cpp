#include "ComparisonRunner.h"

#include <QFile>
#include <QFutureWatcher>
#include <QPointer>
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
    m_runLayout = m_layout;
    m_hasLayout = true;
  } else {
    m_layoutError = QString::fromStdString(loaded.error.message);
  }
  connect(m_watcher, &QFutureWatcher<pick::ComparisonReport>::finished, this, [this] {
    m_running = false;
    m_cancelled = m_cancelFlag && m_cancelFlag->load();
    m_report = m_watcher->result();
    emit finished(m_report);
  });
}

ComparisonRunner::~ComparisonRunner() {
  if (m_cancelFlag) m_cancelFlag->store(true);
  if (m_watcher->isRunning()) m_watcher->waitForFinished();
}

std::size_t ComparisonRunner::caseCount() const {
  return m_layout.sets.size() * m_layout.place_points.size() * m_layout.workpieces.size();
}

bool ComparisonRunner::start(const std::optional<pick::ComparisonSet>& extra) {
  if (m_running || !m_hasLayout) return false;
  m_running = true;
  m_cancelled = false;
  m_runLayout = m_layout;
  if (extra) m_runLayout.sets.push_back(*extra);
  const pick::ComparisonLayout layout = m_runLayout;
  auto flag = std::make_shared<std::atomic<bool>>(false);
  m_cancelFlag = flag;
  QPointer<ComparisonRunner> self(this);
  // Set by set, so that progress can be reported and a cancel is honoured between sets. Each
  // set's cases are exactly run_comparison's for the whole layout (the sets are independent).
  m_watcher->setFuture(QtConcurrent::run([layout, flag, self] {
    pick::ComparisonOptions opts;
    opts.timing_repeats = 5;
    pick::ComparisonReport all;
    const int total = static_cast<int>(layout.sets.size());
    for (int k = 0; k < total && !flag->load(); ++k) {
      pick::ComparisonLayout one = layout;
      one.sets = {layout.sets[static_cast<std::size_t>(k)]};
      auto part = pick::run_comparison(one, opts);
      for (auto& c : part.cases) {
        c.set_index = static_cast<std::size_t>(k);
        all.cases.push_back(std::move(c));
      }
      for (auto& s : part.summaries) all.summaries.push_back(std::move(s));
      QMetaObject::invokeMethod(
          self.data(), [self, k, total] { if (self) emit self->progress(k + 1, total); }, Qt::QueuedConnection);
    }
    return all;
  }));
  return true;
}

void ComparisonRunner::cancel() {
  if (m_running && m_cancelFlag) m_cancelFlag->store(true);
}

}  // namespace pickline::gui
