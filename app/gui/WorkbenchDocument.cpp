#include "WorkbenchDocument.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QJsonParseError>
#include <QJsonValue>
#include <cmath>
#include <string>

namespace pickline::gui {

namespace {

constexpr double kMaxMagnitude = 1e6;  // [mm], [mm/s]
const char* const kMember = "workbench";

// The keys of one object, exactly (unknown members are typos, as in the cell).
Validation checkKeys(const QJsonObject& o, const QString& pointer, const QStringList& keys) {
  for (const auto& k : o.keys())
    if (!keys.contains(k))
      return Validation::invalid((pointer + QLatin1Char('/') + k).toStdString(),
                                 QStringLiteral("%1/%2: unknown member (allowed: %3)")
                                     .arg(pointer, k, keys.join(QStringLiteral(", ")))
                                     .toStdString());
  for (const auto& k : keys)
    if (!o.contains(k))
      return Validation::invalid((pointer + QLatin1Char('/') + k).toStdString(),
                                 QStringLiteral("%1/%2: missing member").arg(pointer, k).toStdString());
  return Validation::valid();
}

Validation readNumber(const QJsonObject& o, const QString& pointer, const QString& key, const char* what,
                      const char* unit, double& out) {
  const QString p = pointer + QLatin1Char('/') + key;
  const QJsonValue v = o.value(key);
  if (!v.isDouble() || !std::isfinite(v.toDouble()) || std::abs(v.toDouble()) > kMaxMagnitude)
    return Validation::invalid(p.toStdString(),
                               QStringLiteral("%1: %2 must be a finite number in [-1e+06, 1e+06] %3, got %4")
                                   .arg(p, QString::fromLatin1(what), QString::fromLatin1(unit),
                                        v.isDouble() ? QString::number(v.toDouble(), 'g', 17)
                                                     : QString::fromUtf8(QJsonDocument(QJsonObject{{key, v}})
                                                                             .toJson(QJsonDocument::Compact)))
                                   .toStdString());
  out = v.toDouble();
  return Validation::valid();
}

Validation readObject(const QJsonObject& parent, const QString& pointer, const QString& key, QJsonObject& out) {
  const QJsonValue v = parent.value(key);
  if (!v.isObject())
    return Validation::invalid((pointer + QLatin1Char('/') + key).toStdString(),
                               QStringLiteral("%1/%2: must be an object").arg(pointer, key).toStdString());
  out = v.toObject();
  return Validation::valid();
}

Validation readState(const QJsonValue& value, WorkbenchState& s) {
  const QString root = QStringLiteral("/workbench");
  if (!value.isObject())
    return Validation::invalid(root.toStdString(), "/workbench: must be an object");
  const QJsonObject o = value.toObject();
  if (auto v = checkKeys(o, root, {QStringLiteral("effector"), QStringLiteral("workpiece"), QStringLiteral("level_move")});
      !v.ok())
    return v;
  QJsonObject e, d, l;
  for (auto [key, obj] : {std::pair{QStringLiteral("effector"), &e}, std::pair{QStringLiteral("workpiece"), &d},
                          std::pair{QStringLiteral("level_move"), &l}})
    if (auto v = readObject(o, root, key, *obj); !v.ok()) return v;
  const QString pe = root + QStringLiteral("/effector"), pd = root + QStringLiteral("/workpiece"),
                pl = root + QStringLiteral("/level_move");
  const QStringList xy{QStringLiteral("x"), QStringLiteral("y")};
  if (auto v = checkKeys(e, pe, xy); !v.ok()) return v;
  if (auto v = checkKeys(d, pd, xy); !v.ok()) return v;
  if (auto v = checkKeys(l, pl, {QStringLiteral("distance"), QStringLiteral("start_velocity"),
                                 QStringLiteral("end_velocity")});
      !v.ok())
    return v;
  if (auto v = readNumber(e, pe, QStringLiteral("x"), "E_x (effector x)", "mm", s.effector.x); !v.ok()) return v;
  if (auto v = readNumber(e, pe, QStringLiteral("y"), "E_y (effector y)", "mm", s.effector.y); !v.ok()) return v;
  if (auto v = readNumber(d, pd, QStringLiteral("x"), "D_x (workpiece x)", "mm", s.workpiece.x); !v.ok()) return v;
  if (auto v = readNumber(d, pd, QStringLiteral("y"), "D_y (workpiece y)", "mm", s.workpiece.y); !v.ok()) return v;
  if (auto v = readNumber(l, pl, QStringLiteral("distance"), "L (level move distance)", "mm", s.distance); !v.ok())
    return v;
  if (auto v = readNumber(l, pl, QStringLiteral("start_velocity"), "v_s (start velocity)", "mm/s", s.start_velocity);
      !v.ok())
    return v;
  if (auto v = readNumber(l, pl, QStringLiteral("end_velocity"), "v_e (end velocity)", "mm/s", s.end_velocity);
      !v.ok())
    return v;
  return Validation::valid();
}

QString number(double v) {
  // Shortest text that reads back to the same double (as the core writes its numbers).
  if (v == 0.0) return QStringLiteral("0");
  return QString::number(v, 'g', QLocale::FloatingPointShortest);
}

}  // namespace

DocumentLoad parseDocument(const QByteArray& text) {
  DocumentLoad out;
  QJsonParseError err{};
  const QJsonDocument doc = QJsonDocument::fromJson(text, &err);
  if (err.error != QJsonParseError::NoError || !doc.isObject() || !doc.object().contains(QLatin1String(kMember))) {
    // A plain cell (or malformed JSON): the core parses it and names the problem.
    out.cell = cell::parse_cell_json(std::string_view(text.constData(), static_cast<std::size_t>(text.size())));
    return out;
  }
  QJsonObject root = doc.object();
  WorkbenchState state;
  out.error = readState(root.value(QLatin1String(kMember)), state);
  if (out.error.ok()) out.state = state;
  root.remove(QLatin1String(kMember));
  const QByteArray rest = QJsonDocument(root).toJson(QJsonDocument::Indented);
  out.cell = cell::parse_cell_json(std::string_view(rest.constData(), static_cast<std::size_t>(rest.size())));
  return out;
}

QByteArray documentText(const cell::Cell& c, const WorkbenchState& s) {
  QByteArray text = QByteArray::fromStdString(cell::to_json_text(c));
  // The core's text ends with "}\n": the member goes before that brace.
  const qsizetype close = text.lastIndexOf('}');
  if (close < 0) return text;
  QByteArray tail = QStringLiteral(",\n  \"workbench\": {\n"
                                   "    \"effector\": {\"x\": %1, \"y\": %2},\n"
                                   "    \"workpiece\": {\"x\": %3, \"y\": %4},\n"
                                   "    \"level_move\": {\"distance\": %5, \"start_velocity\": %6, \"end_velocity\": %7}\n"
                                   "  }\n")
                        .arg(number(s.effector.x), number(s.effector.y), number(s.workpiece.x), number(s.workpiece.y),
                             number(s.distance), number(s.start_velocity), number(s.end_velocity))
                        .toUtf8();
  // Drop the whitespace before the closing brace so that the member follows the last value.
  qsizetype end = close;
  while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == ' ')) --end;
  return text.left(end) + tail + text.mid(close);
}

}  // namespace pickline::gui
