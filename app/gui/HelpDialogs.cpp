#include "HelpDialogs.h"

#include <QDialog>
#include <QDialogButtonBox>
#include <QTextBrowser>
#include <QVBoxLayout>

namespace pickline::gui {

QString userGuideHtml() {
  return QObject::tr(R"(<h2>Pickline workbench — user guide</h2>
<p>The workbench plans the robot's moves for one pick: the <b>level move</b> (a jerk-limited
7-segment S-curve), the <b>door path</b> of a pick cycle (up, level, down) and the <b>pick
position</b> where the effector E meets the workpiece D on the moving belt. Change a number on the
left, drag E or D, and every view replans at once.</p>

<h3>Parameters (left)</h3>
<ul>
<li><b>Level move</b>: F (cruise velocity), a<sub>max</sub>, J<sub>max</sub>, v<sub>s</sub>,
v<sub>e</sub> and the distance L. The limit sliders span a third below to half above the value
(release the slider to re-centre it); type any value in the box.</li>
<li><b>Door path and conveyor</b>: the <b>pick</b> mode, belt speed v<sub>c</sub>, the heights
L<sub>up</sub> and L<sub>down</sub>, the corner radius r, the sampling period T<sub>s</sub>.
<b>Pick: static</b> is the paper's pick (the door path ends at rest over the predicted point);
<b>tracking</b> meets the workpiece at its velocity (M), follows it for the descent, the grip and the
lift, and leaves back to E: the profiles show its x (along the belt), y and z, the workspace its path,
M, the follow and the leave point, the table its times beside the static pick's. Saved with the cell
(/strategy/pick_mode); every change can be undone.</li>
<li><b>Effector E and workpiece D</b>: their coordinates in the cell frame (or drag them in the
Workspace view). They are saved with the cell and every change can be undone.</li>
<li><b>Presets</b>: the paper's parameter sets (Table 1 (a)-(e), Table 2); hover an entry for its
values; the set whose values are shown stays selected.</li>
<li>An invalid value is named under its field with its unit and allowed range. Until it is
corrected every view shows the <b>last valid plan</b>, marked <b>STALE</b>, and Save refuses.</li>
</ul>

<h3>Profiles</h3>
<p>Jerk j, acceleration a, velocity v and position s of the level move (or of the door path) on one
time axis. Grey dashed lines are the segment ends t1..t7; red dashed lines the limits. The y axes
fit the curves ("y: fit limits" also shows the limit lines); a limit off the scale is named in the
plot's corner.</p>
<ul>
<li><b>Parts I, II, III</b> (bar above the plots): the S-curve's shape depends on L.
<b>Part I</b> (L &le; R1): too short to reach a<sub>max</sub> — the acceleration is a triangle,
no cruise. <b>Part I-II</b> (R1 &lt; L &le; R2, only when v<sub>s</sub> &ne; v<sub>e</sub>):
a<sub>max</sub> is held only on the side with the larger velocity change. <b>Part II</b>
(R2 &lt; L &le; R3): a<sub>max</sub> is held on both sides but F is not reached — no cruise.
<b>Part III</b> (L &gt; R3): all seven segments, with a cruise at F. R1, R2, R3 are the distances
whose peak velocity is just enough for the next shape.</li>
<li><b>Cursors A/B</b>: two vertical cursors (drag them); the bar shows Δt, Δj, Δa, Δv, Δs.</li>
<li><b>Pin as A</b>: keeps the current profile (grey dashed) so the next change (B) can be compared
with it; ΔT is shown.</li>
<li><b>Segments</b> (below): the seven segments with duration and j, a, v, s at start and end
(absent segments are grey). <b>Joints</b>: q1..q4 of the door path and their velocities and
accelerations from the 1 ms inverse-kinematics check, as % of each joint's limit (red lines =
100 %), with the first violation.</li>
<li>Wheel or drag zooms time, Shift+drag pans, double-click resets; right-click exports one plot.</li>
</ul>

<h3>Workspace (top-down, cell frame)</h3>
<p>Robot base and its workspace annulus, the pick window and the pick area (green), conveyor I with
the workpiece D and its path, conveyor II with the place points P1.., the effector E with the
circles R2 and R3 (a pick inside R2 is a part I move from E, between R2 and R3 part II, beyond R3
part III). D's path is cut into <b>intervals</b> by the <b>critical points c1, c2, …</b> (entries
and exits of the area, crossings of R2 and R3, the closest approach to E); on each interval the
pick-time equation has one form, which is what the proposed method solves. The picks of the
three methods are drawn (selected solid, others dashed); hover anything for its numbers.
"Not executable" lists why a pick cannot be run: D off the belt, a level move through the base
column (inside the inner circle), a joint limit of the door path.</p>
<p><b>Wait</b>: when the robot is at the area's edge before the workpiece, it waits; the pick time T is
then the move time plus the wait (shown as "WAIT … s").</p>
<p><b>Trajectory cases</b>: alpha — D's path in the area meets parts I, II and III; beta — only
II and III; gamma — only III.</p>

<h3>Comparison</h3>
<p>The study of the paper's layout: every parameter set × place point × workpiece ("case"),
solved by proposed, ni (Newton-Raphson) and exhaustive (the optimum). The chart shows the picking
time per case; the table the means per set and method.</p>

<h3>Pick prediction (bottom)</h3>
<p>The three methods side by side: T (pick time) = T_total (motion) + wait, the pick point, the
part, the interval and the solver's iterations; infeasibility reasons in red.</p>
)");
}

QString shortcutsHtml() {
  const QList<QPair<QString, QString>> rows{
      {QStringLiteral("Ctrl+N / Ctrl+O / Ctrl+S / Ctrl+Shift+S"), QObject::tr("New, Open, Save, Save As")},
      {QStringLiteral("Ctrl+Z / Ctrl+Shift+Z or Ctrl+Y"), QObject::tr("Undo, Redo (every edit, drags of E and D too)")},
      {QStringLiteral("Ctrl+1 … Ctrl+4"), QObject::tr("Profiles, Workspace, Comparison, 3D view")},
      {QStringLiteral("Ctrl+D"), QObject::tr("Door-path mode of the profile plots")},
      {QStringLiteral("Ctrl+E"), QObject::tr("Export the current view as PNG")},
      {QStringLiteral("F1"), QObject::tr("User guide")},
      {QStringLiteral("Ctrl+Q"), QObject::tr("Quit")},
      {QObject::tr("Profiles: wheel, drag"), QObject::tr("zoom time; Shift+drag or middle button pans")},
      {QObject::tr("Profiles: + / − / ← / → / 0"), QObject::tr("zoom in, out, pan, reset")},
      {QObject::tr("Profiles: double-click"), QObject::tr("reset zoom")},
      {QObject::tr("Workspace: drag E or D"), QObject::tr("move them (undoable)")},
      {QObject::tr("Workspace: wheel, drag background, double-click"), QObject::tr("zoom, pan, fit")},
  };
  QString html = QObject::tr("<h3>Keyboard and mouse</h3><table cellspacing='0' cellpadding='4'>");
  for (const auto& [k, v] : rows)
    html += QStringLiteral("<tr><td><b>%1</b></td><td>%2</td></tr>").arg(k.toHtmlEscaped(), v.toHtmlEscaped());
  return html + QStringLiteral("</table>");
}

QWidget* showHelpWindow(QWidget* parent, const QString& title, const QString& html, const char* name) {
  auto* dlg = parent->findChild<QDialog*>(QString::fromLatin1(name));
  if (!dlg) {
    dlg = new QDialog(parent);
    dlg->setObjectName(QString::fromLatin1(name));
    dlg->setWindowTitle(title);
    auto* layout = new QVBoxLayout(dlg);
    auto* text = new QTextBrowser(dlg);
    text->setObjectName(QStringLiteral("helpText"));
    text->setOpenExternalLinks(false);
    text->setHtml(html);
    layout->addWidget(text);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dlg);
    QObject::connect(buttons, &QDialogButtonBox::rejected, dlg, &QDialog::close);
    layout->addWidget(buttons);
    dlg->resize(640, 560);
  }
  dlg->show();
  dlg->raise();
  return dlg;
}

}  // namespace pickline::gui
