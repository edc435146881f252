#pragma once
//! \file The cell's history in SQLite through Qt SQL (docs/history.md): runs, picks, alarms, link
//! events, line states and the shift each row belongs to. One database file per cell. The schema
//! is versioned (PRAGMA user_version = kSchemaVersion) and migrated on open; the file is in WAL
//! mode. HistoryDatabase is one connection (one thread); HistoryWriter batches rows on its own
//! thread (one transaction per batch, at most `flushMs` behind). The queries and the shift report
//! are what a GUI dashboard binds to; `pickline-cli history` prints them.
//!
//! Times: `*Utc` fields are UTC seconds since 1970 [s]; `*Time` fields are the controller's
//! clock of the run [s] (as in sim::RunRecord); positions in the cell frame [mm].

#include <QMap>
#include <QString>
#include <QStringList>
#include <QVector>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace pickline::history {

//! `utc` [s since 1970] as ISO 8601 with milliseconds and a "Z" (2026-12-15T06:00:00.000Z).
[[nodiscard]] QString isoUtc(double utc);

//! The schema this code writes; older files are migrated on open (docs/history.md).
inline constexpr int kSchemaVersion = 2;

//! A run of `pickline-cli run` (or a replay of one).
struct RunRow {
  qint64 id{0};           //!< row id (assigned by the database)
  QString uuid;           //!< unique id of the run
  QString source;         //!< "live" or "replay"
  QString cell;           //!< the cell's name or file
  double startedUtc{0.0};  //!< [s]
  std::optional<double> endedUtc;  //!< [s]; empty while running or after a crash
  QString endReason;      //!< "completed", "link_failed", ... ("" while running)
  QString summaryJson;    //!< the summary the run printed ("" until it ended)
  QString recording;      //!< the --record file, if any
};

//! A shift: a planned window of the line.
struct ShiftRow {
  qint64 id{0};              //!< row id
  QString name;              //!< "YYYY-MM-DD.N": N-th shift starting that UTC day
  double plannedStartUtc{0.0};  //!< [s]
  double plannedEndUtc{0.0};    //!< [s]
};

//! One workpiece of a run: what was detected, predicted, executed, and the outcome.
struct PickRow {
  qint64 runId{0};         //!< runs.id
  qint64 shiftId{0};       //!< shifts.id (the shift of decidedUtc)
  int epoch{0};            //!< controller connection epoch
  quint64 workpieceId{0};  //!< the camera's id
  QString kind;            //!< workpiece kind token ("" for an id gap)
  bool detected{false};    //!< false: an id gap (never reported)
  double detectionTime{0.0};  //!< [s, controller]
  double detectionX{0.0};     //!< [mm]
  double detectionY{0.0};     //!< [mm]
  double arrivalTime{0.0};    //!< at the belt entry [s, controller]
  double decisionTime{0.0};   //!< committed or dropped [s, controller]
  bool committed{false};      //!< a pick cycle was planned for it
  double predictedPickTime{0.0};  //!< planned pick instant [s, controller]
  double predictedX{0.0};         //!< planned pick point [mm]
  double predictedY{0.0};         //!< [mm]
  int placeIndex{-1};             //!< place point of its cycle
  bool measured{false};           //!< the pick instant was measured from the feedback
  double executedPickTime{0.0};   //!< measured pick instant [s, controller]
  double toolX{0.0};              //!< tool at the pick [mm]
  double toolY{0.0};              //!< [mm]
  double timingErrorMs{0.0};      //!< executed - predicted [ms]
  double positionErrorMm{0.0};    //!< |tool - workpiece| at the pick [mm]
  QString outcome;                //!< "picked", "missed", "unfinished"
  QString cause;                  //!< sim::RunMissCause token when not picked ("" when picked)
  QString message;                //!< what happened (refusals, alarms, links)
  int errorId{0};                 //!< controller error id of a refusal
  double decidedUtc{0.0};         //!< when the client decided it [s, UTC]
  bool operator==(const PickRow&) const = default;
};

//! An alarm raised by the controller.
struct AlarmRow {
  qint64 runId{0};
  qint64 shiftId{0};
  double utc{0.0};            //!< raised (seen by the client) [s, UTC]
  int alarmId{0};             //!< controller alarm id
  QString text;               //!< its text (vendor table)
  std::optional<double> acknowledgedUtc;  //!< operator acknowledge [s, UTC] (GUI)
  std::optional<double> clearedUtc;       //!< cleared [s, UTC]
  bool operator==(const AlarmRow&) const = default;
};

//! A change of the links or of the line's running state.
struct LinkEventRow {
  qint64 runId{0};
  qint64 shiftId{0};
  double utc{0.0};  //!< [s, UTC]
  QString link;     //!< "robot", "encoder", "detections", or "line"
  QString event;    //!< "up", "down" (a link); "running", "stopped", "lost", "reconnected" (the line)
  QString detail;   //!< reason
  bool operator==(const LinkEventRow&) const = default;
};

//! Which picks a query returns. Empty lists match everything.
struct PickQuery {
  std::optional<QString> shift;    //!< shift name
  std::optional<double> fromUtc;   //!< decidedUtc >= from [s]
  std::optional<double> toUtc;     //!< decidedUtc < to [s]
  QStringList kinds;               //!< kind tokens
  QStringList outcomes;            //!< "picked", "missed", "unfinished"
  QStringList causes;              //!< miss cause tokens
  std::optional<qint64> runId;     //!< one run
};

//! The columns of a pick table: the columns of `pickline-cli history --csv`, in its order (the
//! GUI's history browser shows and sorts by them).
enum class PickColumn {
  RunId, Shift, Epoch, WorkpieceId, Kind, Detected, DecidedUtc, DetectionTime, DetectionX, DetectionY,
  PredictedPickTime, PredictedX, PredictedY, ExecutedPickTime, ToolX, ToolY, TimingErrorMs, PositionErrorMm,
  Outcome, Cause, Message
};
inline constexpr int kPickColumnCount = 21;

//! The order of a pick query: one column, then (always) decided time, run, epoch, workpiece id.
struct PickOrder {
  PickColumn column{PickColumn::DecidedUtc};  //!< primary sort key
  bool descending{false};                     //!< of the primary key only
};

//! CSV header names of the pick columns ("run_id", "shift", ...), one per PickColumn.
[[nodiscard]] QStringList pickCsvHeader();
//! One pick's CSV fields, unquoted (empty for NULL: detection of an id gap, prediction of an
//! uncommitted workpiece, execution of an unmeasured one); what picksCsv writes.
[[nodiscard]] QStringList pickCsvFields(const PickRow& pick, const QString& shiftName);

//! The shift report (counts, rates, misses by cause, alarms, availability): the data a GUI
//! renders as PDF/PNG and `pickline-cli history --report` prints as JSON.
struct ShiftReport {
  ShiftRow shift;                    //!< the shift
  double plannedS{0.0};              //!< planned time: the shift's window [s]
  double runningS{0.0};              //!< time the line was running inside the window [s]
  double availability{0.0};          //!< runningS / plannedS, in [0, 1]
  qint64 workpieces{0};              //!< pick rows of the shift
  qint64 picked{0};                  //!< outcome picked
  qint64 missed{0};                  //!< outcome missed
  qint64 unfinished{0};              //!< outcome unfinished
  QMap<QString, qint64> missesByCause;  //!< cause token -> count (missed and unfinished)
  QMap<QString, qint64> byKind;      //!< kind -> picked count
  double picksPerMinRunning{0.0};    //!< picked per minute of running time
  double picksPerMinPlanned{0.0};    //!< picked per minute of planned time
  double timingErrorMeanMs{0.0};     //!< mean |timing error| of measured picks [ms]
  double timingErrorP95Ms{0.0};      //!< nearest-rank 95th percentile [ms]
  double positionErrorMeanMm{0.0};   //!< [mm]
  double positionErrorP95Mm{0.0};    //!< [mm]
  qint64 runs{0};                    //!< runs with rows in the shift
  QVector<AlarmRow> alarms;          //!< alarms of the shift in time order
  qint64 linkLosses{0};              //!< "lost" line events
  //! The report as JSON text (docs/history.md).
  [[nodiscard]] QString toJson() const;
};

//! Shift pattern: the UTC times of day at which shifts start (default 06:00, 14:00, 22:00);
//! a shift lasts until the next start.
struct ShiftPattern {
  QVector<int> startMinutes{360, 840, 1320};  //!< minutes after 00:00 UTC, ascending, in [0, 1440)
  //! "06:00,14:00,22:00" -> minutes; empty optional with `error` on bad text.
  static std::optional<ShiftPattern> parse(const QString& text, QString* error);
  [[nodiscard]] QString toString() const;
  //! The shift containing `utc`: name, start, end.
  [[nodiscard]] ShiftRow shiftAt(double utc) const;
};

//! One connection to a history file (use it on one thread).
class HistoryDatabase {
 public:
  HistoryDatabase();
  ~HistoryDatabase();
  HistoryDatabase(const HistoryDatabase&) = delete;
  HistoryDatabase& operator=(const HistoryDatabase&) = delete;

  //! Opens or creates `path`, sets WAL, migrates an older schema to kSchemaVersion. A file
  //! written by a newer Pickline (user_version > kSchemaVersion) is refused.
  bool open(const QString& path, QString* error);
  void close();
  [[nodiscard]] bool isOpen() const;
  //! PRAGMA user_version of the open file.
  [[nodiscard]] int schemaVersion() const;
  //! The journal mode ("wal").
  [[nodiscard]] QString journalMode() const;

  //! The shift pattern stored in the file (meta table).
  [[nodiscard]] ShiftPattern shiftPattern() const;
  bool setShiftPattern(const ShiftPattern& pattern, QString* error = nullptr);
  //! The shift containing `utc` (created from the pattern when new).
  qint64 shiftIdAt(double utc);
  //! Every shift with rows, in time order.
  [[nodiscard]] QVector<ShiftRow> shifts() const;
  [[nodiscard]] std::optional<ShiftRow> shift(const QString& name) const;

  //! Writing (HistoryWriter does it in batches). All return false with `error` on failure.
  bool begin();
  bool commit(QString* error = nullptr);
  void rollback();
  qint64 insertRun(const RunRow& run, QString* error = nullptr);
  bool finishRun(qint64 runId, double endedUtc, const QString& endReason, const QString& summaryJson,
                 QString* error = nullptr);
  //! Insert or replace the pick of (run, epoch, workpiece): a later decision of the same
  //! workpiece updates its row (never a duplicate).
  bool upsertPick(const PickRow& pick, QString* error = nullptr);
  bool insertAlarm(const AlarmRow& alarm, QString* error = nullptr);
  bool insertLinkEvent(const LinkEventRow& event, QString* error = nullptr);

  //! Queries.
  [[nodiscard]] QVector<RunRow> runs() const;
  [[nodiscard]] QVector<PickRow> picks(const PickQuery& query) const;
  [[nodiscard]] QVector<AlarmRow> alarms(const PickQuery& query) const;
  [[nodiscard]] QVector<LinkEventRow> linkEvents(const PickQuery& query) const;
  //! The row ids (picks.id) of the picks of `query` in `order`: what a lazy table model holds.
  [[nodiscard]] QVector<qint64> pickIds(const PickQuery& query, const PickOrder& order = {}) const;
  //! The picks with these row ids, in the order given (ids not in the file are skipped).
  [[nodiscard]] QVector<PickRow> picksByIds(const QVector<qint64>& ids) const;
  //! Number of picks of `query` (SELECT count(*)).
  [[nodiscard]] qint64 pickCount(const PickQuery& query) const;
  //! Distinct kinds and miss causes in the file, sorted ("" for the cause of picked rows).
  [[nodiscard]] QStringList pickKinds() const;
  [[nodiscard]] QStringList pickCauses() const;
  //! The picks of `query` as CSV (header line, RFC 4180 quoting, '\n' line ends).
  [[nodiscard]] QString picksCsv(const PickQuery& query) const;
  //! The report of one shift; empty optional when the shift is unknown.
  [[nodiscard]] std::optional<ShiftReport> shiftReport(const QString& shiftName) const;

 private:
  bool migrate(QString* error);
  struct Impl;
  std::unique_ptr<Impl> d;
};

//! Counts of one committed batch (the writer's progress report).
struct BatchReport {
  quint64 batch{0};           //!< 1, 2, ...
  int picks{0};               //!< pick rows in the batch
  int alarms{0};
  int linkEvents{0};
  quint64 totalPicks{0};      //!< pick rows written since start (upserts count once per row)
  QStringList pickKeys;       //!< "epoch/id" of the batch's pick rows
};

//! Writes rows in batches on its own thread: each batch is one transaction, committed at most
//! `flushMs` after its first row. A kill of the process loses at most the batch being built.
class HistoryWriter {
 public:
  struct Options {
    int flushMs{250};  //!< the writer commits this often (<= 1000 per issue 10)
    std::function<void(const BatchReport&)> onBatch;  //!< called on the writer thread after each commit
  };
  HistoryWriter(QString path, Options options);
  ~HistoryWriter();

  //! Opens (and migrates) the file on the writer thread; false with `error`.
  bool start(QString* error);
  //! Queues a run; rows given with this `uuid` belong to it.
  void beginRun(const RunRow& run);
  void addPick(const QString& runUuid, PickRow pick);
  void addAlarm(const QString& runUuid, AlarmRow alarm);
  void addLinkEvent(const QString& runUuid, LinkEventRow event);
  void endRun(const QString& runUuid, double endedUtc, const QString& endReason, const QString& summaryJson);
  //! Commits what is queued and stops the thread.
  void stop();
  //! The first write error ("" if none).
  [[nodiscard]] QString error() const;

 private:
  struct Op;
  void loop();
  void push(Op op);
  QString m_path;
  Options m_options;
  std::thread m_thread;
  mutable std::mutex m_mutex;
  std::condition_variable m_cv;
  std::vector<Op> m_queue;
  bool m_stop{false};
  bool m_started{false};
  bool m_openDone{false};
  bool m_openOk{false};
  QString m_error;
};

}  // namespace pickline::history
