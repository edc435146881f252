#pragma once
//! \file Help > User guide and Help > Keyboard shortcuts: what each view shows, how to read the
//! S-curve parts I-III, the intervals and critical points, and every shortcut of the window.

#include <QString>

class QWidget;

namespace pickline::gui {

//! The user guide as HTML (also shown by `userGuideDialog`).
[[nodiscard]] QString userGuideHtml();
//! The keyboard shortcuts as an HTML table.
[[nodiscard]] QString shortcutsHtml();
//! A non-modal window with `html` (title `title`), object name `name`; returns it (owned by `parent`).
QWidget* showHelpWindow(QWidget* parent, const QString& title, const QString& html, const char* name);

}  // namespace pickline::gui
