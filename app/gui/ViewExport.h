#pragma once
//! \file Export of what the views show: a widget as PNG or SVG, the plotted profile samples as CSV.

#include <QString>

#include "WorkbenchPlan.h"

class QWidget;

namespace pickline::gui {

//! Renders `widget` (with its children) to `fileName`: SVG when the suffix is .svg, else a
//! raster image in the suffix's format. False when the file cannot be written.
bool renderWidgetToFile(QWidget* widget, const QString& fileName);

//! Writes the samples of the level move (`t_s,j_mm_s3,a_mm_s2,v_mm_s,s_mm`) or, in door-path mode,
//! of the door path (plus `x_mm,y_mm,z_mm,move`) of `plan` to `fileName` (written whole or not at
//! all); in door-path mode with a planned tracking pick, its axes instead (belt frame:
//! `t_s,x_mm,y_mm,z_mm,vx_mm_s,...,jz_mm_s3`, then `x_cell_mm,y_cell_mm,phase`). False when the file
//! cannot be written.
bool writeProfileCsv(const QString& fileName, const WorkbenchPlan& plan, bool doorPath);

}  // namespace pickline::gui
