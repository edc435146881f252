#include "profile/ProfileSummary.h"

#include <QObject>
#include <algorithm>

#include "profile/PlotStyle.h"

namespace pickline::widgets::profile {

namespace {

QString latin1(std::string_view s) { return QString::fromLatin1(s.data(), static_cast<qsizetype>(s.size())); }

// "T_m" -> "T<sub>m</sub>" (escaped).
QString subscripted(const std::string& label) {
  const QString t = QString::fromStdString(label).toHtmlEscaped();
  const auto u = t.indexOf(QLatin1Char('_'));
  return u < 0 ? t : t.left(u) + QStringLiteral("<sub>") + t.mid(u + 1) + QStringLiteral("</sub>");
}

}  // namespace

QString summaryHtml(const ProfilePlotData& data) {
  if (!data.axes.empty()) {
    // Tracking mode: the key times, then the axes' line styles (the legend of the plots).
    QStringList parts;
    for (const auto& [label, value] : data.figures)
      parts << QStringLiteral("%1 = <b>%2 s</b>").arg(subscripted(label)).arg(value, 0, 'f', 3);
    QStringList legend;
    for (std::size_t k = 0; k < data.axes.size(); ++k)
      legend << QStringLiteral("<span style=\"color:%1\">%2 %3</span>")
                    .arg(k == 0 ? QStringLiteral("#202020") : axisColor(static_cast<int>(k)).name(),
                         QString::fromUtf8(axisDash(static_cast<int>(k))),
                         QString::fromStdString(data.axes[k].label).toHtmlEscaped());
    return QStringLiteral("<b>%1</b> &nbsp; %2 &nbsp;&nbsp; %3")
        .arg(QString::fromStdString(data.title).toHtmlEscaped(), parts.join(QStringLiteral(" &nbsp; ")),
             legend.join(QStringLiteral(" &nbsp;")));
  }
  if (data.moves.empty() && !data.title.empty())
    return QStringLiteral("<i>%1</i>").arg(QString::fromStdString(data.title).toHtmlEscaped());
  if (data.moves.empty()) return QObject::tr("<i>No profile</i>");
  if (data.moves.size() == 1) {
    const auto& p = data.moves.front().profile;
    // R1..R3 are on the segmentation bar below, the segment durations in the segment table: the
    // line stays short enough for the tool buttons beside it at 1280 px.
    return QObject::tr("<b>S-curve</b> &nbsp; L = %4 mm &nbsp; T = <b>%1 s</b> &nbsp; v<sub>peak</sub> = %2 mm/s "
                       "&nbsp; part <b>%3</b>")
        .arg(p.duration, 0, 'f', 4)
        .arg(p.v_peak, 0, 'f', 1)
        .arg(latin1(motion::to_string(p.part)))
        .arg(p.input.distance, 0, 'f', 1);
  }
  QStringList parts;
  double total = 0.0;
  for (const auto& m : data.moves) {
    parts << QStringLiteral("T<sub>%1</sub> = %2 s (%3, part %4)")
                 .arg(QString::fromStdString(m.label))
                 .arg(m.profile.duration, 0, 'f', 4)
                 .arg(m.profile.input.distance, 0, 'f', 1)
                 .arg(latin1(motion::to_string(m.profile.part)));
    total += m.profile.duration;
  }
  return QObject::tr("<b>Door path</b> &nbsp; T<sub>total</sub> = <b>%1 s</b> &nbsp; %2")
      .arg(total, 0, 'f', 4)
      .arg(parts.join(QStringLiteral(" &nbsp; ")));
}

QString captionText(const ProfilePlotData& data) {
  QStringList lines;
  if (!data.axes.empty()) {
    QStringList parts;
    for (const auto& [label, value] : data.figures)
      parts << QStringLiteral("%1 = %2 s").arg(QString::fromStdString(label)).arg(value, 0, 'f', 4);
    lines << QStringLiteral("%1: %2").arg(QString::fromStdString(data.title), parts.join(QStringLiteral(", ")));
    for (const auto& a : data.axes)
      lines << QObject::tr("%1: F = %2 mm/s, a_max = %3 mm/s², J_max = %4 mm/s³")
                   .arg(QString::fromStdString(a.label))
                   .arg(a.limits.max_velocity, 0, 'g', 6)
                   .arg(a.limits.max_acceleration, 0, 'g', 6)
                   .arg(a.limits.max_jerk, 0, 'g', 6);
    return lines.join(QLatin1Char('\n'));
  }
  double total = 0.0;
  for (const auto& m : data.moves) {
    const auto& in = m.profile.input;
    lines << QObject::tr("%1: L = %2 mm, v_s = %3 mm/s, v_e = %4 mm/s, F = %5 mm/s, a_max = %6 mm/s², "
                         "J_max = %7 mm/s³ -> T = %8 s, part %9")
                 .arg(QString::fromStdString(m.label))
                 .arg(in.distance, 0, 'g', 6)
                 .arg(in.start_velocity, 0, 'g', 6)
                 .arg(in.end_velocity, 0, 'g', 6)
                 .arg(in.limits.max_velocity, 0, 'g', 6)
                 .arg(in.limits.max_acceleration, 0, 'g', 6)
                 .arg(in.limits.max_jerk, 0, 'g', 6)
                 .arg(m.profile.duration, 0, 'f', 4)
                 .arg(latin1(motion::to_string(m.profile.part)));
    total += m.profile.duration;
  }
  if (data.moves.size() > 1) lines << QObject::tr("door path: T_total = %1 s").arg(total, 0, 'f', 4);
  return lines.join(QLatin1Char('\n'));
}

double totalDuration(const ProfilePlotData& data) {
  double end = 0.0;
  for (const auto& ph : data.phases) end = std::max(end, ph.end);
  for (const auto& m : data.moves) end = std::max(end, m.timeOffset + m.profile.duration);
  return end;
}

Boundaries boundariesOf(const ProfilePlotData& data) {
  Boundaries b;
  if (!data.phases.empty()) {
    // Tracking mode: a dashed line at the end of every phase, the phase's name over its span
    // (phases of zero length, e.g. no grip dwell, are not labelled).
    for (const auto& ph : data.phases) {
      b.end = std::max(b.end, ph.end);
      if (!(ph.end > ph.start)) continue;
      b.spans.emplace_back(ph.start, ph.end);
      b.labels << QString::fromStdString(ph.label);
      b.times.push_back(ph.end);
    }
    return b;
  }
  const bool door = data.moves.size() > 1;
  for (const auto& m : data.moves) {
    b.end = std::max(b.end, m.timeOffset + m.profile.duration);
    double t = m.timeOffset;
    for (int k = 0; k < 7; ++k) {
      const double dt = m.profile.durations[k];
      if (dt <= 0.0) continue;
      if (!door) {
        b.spans.emplace_back(t, t + dt);
        b.labels << QStringLiteral("t%1").arg(k + 1);
      }
      t += dt;
      if (k < 6 || door) b.times.push_back(t);
    }
    if (door) {
      b.spans.emplace_back(m.timeOffset, m.timeOffset + m.profile.duration);
      b.labels << QString::fromStdString(m.label);
    }
  }
  return b;
}

std::pair<QList<QPointF>, QList<QPointF>> limitLines(const ProfilePlotData& data, int quantity) {
  QList<QPointF> up, lo;
  if (!data.axes.empty()) {
    // Tracking mode: the first axis' (x, along the belt) jerk, acceleration and velocity limits,
    // two-sided (the axes move both ways); no position limit.
    const auto& lim = data.axes.front().limits;
    const double a = 0.0, b = totalDuration(data);
    const double hi = quantity == 0 ? lim.max_jerk : quantity == 1 ? lim.max_acceleration : lim.max_velocity;
    if (quantity <= 2 && hi > 0.0) {
      up << QPointF(a, hi) << QPointF(b, hi);
      lo << QPointF(a, -hi) << QPointF(b, -hi);
    }
    return {up, lo};
  }
  for (const auto& m : data.moves) {
    const auto& lim = m.profile.input.limits;
    const double a = m.timeOffset, b = m.timeOffset + m.profile.duration;
    double hi = 0.0;
    bool twoSided = true;
    switch (quantity) {
      case 0:
        hi = lim.max_jerk;
        break;
      case 1:
        hi = lim.max_acceleration;
        break;
      case 2:
        hi = lim.max_velocity;
        twoSided = false;
        break;
      default:
        hi = m.positionOffset + m.profile.input.distance;
        twoSided = false;
        break;
    }
    up << QPointF(a, hi) << QPointF(b, hi);
    if (twoSided) lo << QPointF(a, -hi) << QPointF(b, -hi);
  }
  return {up, lo};
}

void appendSamplePoints(const std::vector<motion::ProfileState>& samples, int quantity, std::size_t begin,
                        std::size_t end, std::vector<QPointF>& out) {
  for (std::size_t k = begin; k < end; ++k) {
    if (quantity == 0 && k > begin && samples[k].j != samples[k - 1].j)
      out.emplace_back(samples[k].t, samples[k - 1].j);
    out.emplace_back(samples[k].t, valueOf(samples[k], quantity));
  }
}

QList<QPointF> samplePoints(const ProfilePlotData& data, int quantity) {
  std::vector<QPointF> pts;
  pts.reserve(data.samples.size() * (quantity == 0 ? 2 : 1));
  appendSamplePoints(data.samples, quantity, 0, data.samples.size(), pts);
  return QList<QPointF>(pts.begin(), pts.end());
}

}  // namespace pickline::widgets::profile
