// ComparisonView: the chart shows the report's picking time per case for each method, the table
// has one row per set and method, in the shape of the paper's Table 2.
#include "pickline/pick/comparison_study.hpp"
#include "pickline/widgets/ComparisonView.h"

#include <QPushButton>
#include <QTableWidget>
#include <QtTest>

#include <cmath>

using pickline::pick::Method;
using pickline::widgets::ComparisonView;

class ComparisonViewTest : public QObject {
  Q_OBJECT
  pickline::pick::ComparisonLayout m_layout;
  pickline::pick::ComparisonReport m_report;

 private slots:
  void initTestCase() {
    auto loaded = pickline::pick::load_comparison_layout(PICKLINE_SOURCE_DIR "/resources/comparison_layout.json");
    QVERIFY2(loaded.ok(), loaded.error.message.c_str());
    m_layout = loaded.layout;
    QVERIFY(m_layout.sets.size() >= 2);
    m_layout.sets.resize(2);  // keep the test short
    pickline::pick::ComparisonOptions options;
    options.timing_repeats = 1;
    m_report = pickline::pick::run_comparison(m_layout, options);
    QVERIFY(!m_report.cases.empty());
  }

  void chartShowsEachCaseOfTheChosenSet() {
    ComparisonView view;
    view.setReport(m_layout, m_report);
    QVERIFY(view.hasReport());
    for (int set = 0; set < 2; ++set) {
      view.setCurrentSet(set);
      QCOMPARE(view.currentSet(), set);
      for (Method m : {Method::Proposed, Method::Ni, Method::Exhaustive}) {
        const auto pts = view.seriesPoints(m);
        qsizetype expected = 0;
        for (const auto& c : m_report.cases) {
          if (static_cast<int>(c.set_index) != set || c.method != m || !c.result.reachable) continue;
          QVERIFY(expected < pts.size());
          QCOMPARE(pts[expected].x(), static_cast<double>(c.case_index + 1));
          QCOMPARE(pts[expected].y(), c.result.t_total);
          ++expected;
        }
        QCOMPARE(pts.size(), expected);
      }
    }
    // The pick-time measure includes the waiting time.
    view.setTimeMeasure(ComparisonView::TimeMeasure::PickTime);
    const auto pts = view.seriesPoints(Method::Proposed);
    for (const auto& c : m_report.cases)
      if (static_cast<int>(c.set_index) == 1 && c.method == Method::Proposed && c.result.reachable) {
        QCOMPARE(pts.front().y(), c.result.pick_time);
        break;
      }
  }

  void tableHasOneRowPerSetAndMethod() {
    ComparisonView view;
    view.setReport(m_layout, m_report);
    auto* table = view.table();
    QCOMPARE(table->rowCount(), static_cast<int>(m_report.summaries.size()));
    const auto& s = m_report.summaries.front();
    QCOMPARE(table->item(0, 0)->text(), QString::fromStdString(s.set));
    QCOMPARE(table->item(0, 2)->text(), QString::number(s.cases));
    QCOMPARE(table->item(0, 3)->text(), QString::number(s.reachable));
    QCOMPARE(table->item(0, 4)->text(), QString::number(s.mean_t_total, 'f', 4));
  }

  void runButtonAsksTheAppToRun() {
    ComparisonView view;
    QSignalSpy spy(&view, &ComparisonView::runRequested);
    auto* button = view.findChild<QPushButton*>();
    QVERIFY(button);
    button->click();
    QCOMPARE(spy.count(), 1);
    view.setBusy(true, "running");
    QVERIFY(!button->isEnabled());
  }
};

QTEST_MAIN(ComparisonViewTest)
#include "comparison_view_test.moc"
