// WorkbenchModel's planning: cheap replans inline, large ones on the planning thread with the
// event loop running meanwhile, the last valid plan shown until the new one arrives, superseded
// results dropped, queued requests coalesced. The planning thread is real; a test hook (run on
// that thread before each computation) holds a computation so the order of events is fixed.
#include <QSemaphore>
#include <QSignalSpy>
#include <QTimer>
#include <QtTest>
#include <atomic>
#include <mutex>
#include <vector>

#include "CellMapping.h"
#include "WorkbenchModel.h"
#include "pickline/motion/scurve.hpp"
#include "pickline/pick/prediction.hpp"

using pickline::gui::WorkbenchModel;
using pickline::widgets::ParameterSet;

namespace {

// Holds the computation of one generation until released; records what the thread computed.
struct Gate {
  QSemaphore semaphore;
  std::atomic<std::uint64_t> hold{0};
  std::mutex mutex;
  std::vector<std::uint64_t> computed;

  WorkbenchModel::Options options() {
    WorkbenchModel::Options o;
    o.beforeCompute = [this](std::uint64_t generation) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        computed.push_back(generation);
      }
      if (generation == hold.load()) semaphore.acquire();
    };
    return o;
  }
  std::vector<std::uint64_t> computedGenerations() {
    std::lock_guard<std::mutex> lock(mutex);
    return computed;
  }
};

// Released whatever happens, so the model's destructor never waits for a held computation.
struct Release {
  Gate& gate;
  ~Release() { gate.semaphore.release(100); }
};

// A level move that samples to far more than the inline budget: ~7.2 s at 20 us (~360,000
// samples per plot, below the 2 million plot limit).
ParameterSet large(const WorkbenchModel& m) {
  ParameterSet p = m.parameters();
  p.level.distance = 3000.0;
  p.level.start_velocity = p.level.end_velocity = 0.0;
  p.samplePeriod = 2e-5;
  return p;
}

ParameterSet small(const WorkbenchModel& m, double distance) {
  ParameterSet p = m.parameters();
  p.level.distance = distance;
  p.samplePeriod = 0.001;
  return p;
}

// The samples of the level move straight from the core.
std::vector<pickline::motion::ProfileState> coreSamples(const ParameterSet& p) {
  const auto plan = pickline::motion::plan_scurve(p.level);
  if (!plan.ok()) qFatal("plan failed");
  return plan.profile.sample(p.samplePeriod);
}

bool sameStates(const std::vector<pickline::motion::ProfileState>& a,
                const std::vector<pickline::motion::ProfileState>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].t != b[k].t || a[k].j != b[k].j || a[k].a != b[k].a || a[k].v != b[k].v || a[k].s != b[k].s)
      return false;
  return true;
}

}  // namespace

class WorkbenchModelTest : public QObject {
  Q_OBJECT
 private slots:
  void cheapReplansAreInlineAndMatchTheCore() {
    WorkbenchModel m;
    QSignalSpy changed(&m, &WorkbenchModel::planChanged);
    const ParameterSet p = small(m, 420.0);
    QVERIFY(m.setParameters(p));
    // Planned before setParameters returned: no event loop, no planning thread.
    QCOMPARE(changed.count(), 1);
    QVERIFY(!m.isPlanning());
    QCOMPARE(m.plan().generation, m.latestGeneration());
    QVERIFY(sameStates(*m.plan().levelSamples, coreSamples(p)));
    const auto input = pickline::cell::prediction_input(m.cell(), pickline::gui::effectorState(m.cell(), m.effector()),
                                                        pickline::gui::workpieceState(m.cell(), m.workpiece()));
    for (const auto& r : m.plan().predictions) {
      const auto expected = pickline::cell::in_cell_frame(m.cell(), pickline::pick::predict(input, r.method));
      QCOMPARE(r.pick_time, expected.pick_time);
      QCOMPARE(r.pick_point.x, expected.pick_point.x);
    }
  }

  void largeReplansRunOnThePlanningThreadWithTheSameResult() {
    WorkbenchModel inlineModel(WorkbenchModel::Options{std::numeric_limits<std::size_t>::max(), {}});
    WorkbenchModel async;
    const ParameterSet p = large(async);
    QVERIFY(pickline::gui::estimatedSamples([&] {
              pickline::gui::PlanRequest r;
              r.cell = async.cell();
              pickline::gui::applyParameters(p, r.cell);
              r.parameters = p;
              r.effector = async.effector();
              r.workpiece = async.workpiece();
              (void)pickline::gui::validateRequest(r);
              return r;
            }()) > async.options().inlineSampleBudget);
    QVERIFY(inlineModel.setParameters(p));
    QVERIFY(async.setParameters(p));
    QVERIFY(async.isPlanning());
    QVERIFY(async.waitForPlan(120000));
    QCOMPARE(async.plan().generation, async.latestGeneration());
    QCOMPARE(async.plan().parameters, p);
    QVERIFY(sameStates(*async.plan().levelSamples, *inlineModel.plan().levelSamples));
    QVERIFY(sameStates(*async.plan().doorSamples, *inlineModel.plan().doorSamples));
    QVERIFY(sameStates(*async.plan().levelSamples, coreSamples(p)));
    QCOMPARE(async.plan().predictions.size(), std::size_t{3});
    for (std::size_t k = 0; k < 3; ++k)
      QCOMPARE(async.plan().predictions[k].pick_time, inlineModel.plan().predictions[k].pick_time);
    QCOMPARE(async.doorPath().times.t_total, inlineModel.doorPath().times.t_total);
  }

  void aSlowReplanDoesNotBlockTheEventLoopAndTheLastPlanStays() {
    Gate gate;
    WorkbenchModel m(gate.options());
    Release release{gate};
    const auto before = m.sharedPlan();
    const ParameterSet p = large(m);
    gate.hold = m.latestGeneration() + 1;  // the next request's computation is held
    QSignalSpy planning(&m, &WorkbenchModel::planningChanged);
    QSignalSpy changed(&m, &WorkbenchModel::planChanged);
    QVERIFY(m.setParameters(p));
    QVERIFY(m.isPlanning());
    QCOMPARE(planning.count(), 1);
    // The event loop runs while the planning thread works: a 5 ms timer keeps firing.
    int ticks = 0;
    QTimer timer;
    QObject::connect(&timer, &QTimer::timeout, [&] { ++ticks; });
    timer.start(5);
    QTRY_VERIFY_WITH_TIMEOUT(ticks >= 10, 5000);
    // Meanwhile the last valid plan is what is shown.
    QCOMPARE(changed.count(), 0);
    QCOMPARE(m.sharedPlan(), before);
    QVERIFY(m.plan().parameters != p);
    QCOMPARE(m.parameters(), p);  // the request itself is accepted
    gate.semaphore.release();
    QVERIFY(m.waitForPlan(120000));
    QCOMPARE(changed.count(), 1);
    QCOMPARE(m.plan().parameters, p);
    QVERIFY(sameStates(*m.plan().levelSamples, coreSamples(p)));
    QCOMPARE(m.discardedPlans(), std::uint64_t{0});
  }

  void anOutOfOrderResultIsDiscarded() {
    Gate gate;
    WorkbenchModel m(gate.options());
    Release release{gate};
    const ParameterSet slow = large(m);
    gate.hold = m.latestGeneration() + 1;
    QVERIFY(m.setParameters(slow));  // A: held on the planning thread
    QVERIFY(m.isPlanning());
    const ParameterSet fast = small(m, 250.0);
    QVERIFY(m.setParameters(fast));  // B: newer and cheap, planned inline and shown at once
    const auto generationB = m.latestGeneration();
    QCOMPARE(m.plan().generation, generationB);
    QCOMPARE(m.plan().parameters, fast);
    // A finishes after B: it must not replace B.
    QSignalSpy changed(&m, &WorkbenchModel::planChanged);
    gate.semaphore.release();
    QVERIFY(m.waitForPlan(120000));
    QCOMPARE(m.discardedPlans(), std::uint64_t{1});
    QCOMPARE(changed.count(), 0);
    QCOMPARE(m.plan().generation, generationB);
    QCOMPARE(m.plan().parameters, fast);
    QVERIFY(sameStates(*m.plan().levelSamples, coreSamples(fast)));
  }

  void queuedRequestsAreCoalescedToTheNewest() {
    Gate gate;
    WorkbenchModel m(gate.options());
    Release release{gate};
    ParameterSet a = large(m), b = large(m), c = large(m);
    b.level.distance = 3100.0;
    c.level.distance = 3200.0;
    const auto generationA = m.latestGeneration() + 1;
    gate.hold = generationA;
    QVERIFY(m.setParameters(a));  // computing (held)
    QVERIFY(m.setParameters(b));  // waits
    QVERIFY(m.setParameters(c));  // replaces b, which is never computed
    const auto generationC = m.latestGeneration();
    QCOMPARE(m.skippedRequests(), std::uint64_t{1});
    gate.semaphore.release();
    QVERIFY(m.waitForPlan(120000));
    QCOMPARE(gate.computedGenerations(), (std::vector<std::uint64_t>{generationA, generationC}));
    QCOMPARE(m.discardedPlans(), std::uint64_t{1});  // a arrived after c was requested
    QCOMPARE(m.plan().generation, generationC);
    QCOMPARE(m.plan().parameters, c);
    QVERIFY(!m.isPlanning());
  }

  void anInvalidRequestWhilePlanningKeepsTheLastValidOne() {
    Gate gate;
    WorkbenchModel m(gate.options());
    Release release{gate};
    const ParameterSet slow = large(m);
    gate.hold = m.latestGeneration() + 1;
    QVERIFY(m.setParameters(slow));
    ParameterSet bad = slow;
    bad.level.start_velocity = 2.0 * bad.level.limits.max_velocity;  // v_s > F
    QVERIFY(!m.setParameters(bad));
    QVERIFY(!m.validation().ok());
    gate.semaphore.release();
    QVERIFY(m.waitForPlan(120000));
    // The slow plan is still the newest valid request: it is shown, nothing is discarded.
    QCOMPARE(m.discardedPlans(), std::uint64_t{0});
    QCOMPARE(m.plan().parameters, slow);
    QCOMPARE(m.requestedParameters(), bad);
  }

  void draggingDSharesTheLevelSamples() {
    WorkbenchModel m;
    const auto level = m.plan().levelSamples;
    m.setWorkpiece({m.workpiece().x + 25.0, m.workpiece().y});
    QCOMPARE(m.plan().workpiece.x, m.workpiece().x);
    QCOMPARE(m.plan().levelSamples, level);  // same series object: not re-sampled
  }
};

QTEST_MAIN(WorkbenchModelTest)
#include "workbench_model_test.moc"
