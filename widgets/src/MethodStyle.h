#pragma once
// Internal to pickline_widgets: one colour and one label per prediction method, shared by the
// workspace and comparison views so a method looks the same everywhere.
#include <QColor>
#include <QString>

#include "pickline/pick/prediction.hpp"

namespace pickline::widgets::style {

inline QColor methodColor(pick::Method m) {
  switch (m) {
    case pick::Method::Proposed: return {0xd6, 0x27, 0x28};
    case pick::Method::Ni: return {0x94, 0x67, 0xbd};
    case pick::Method::Exhaustive: return {0x1a, 0x7f, 0x1a};
  }
  return Qt::black;
}

inline QString methodLabel(pick::Method m) {
  switch (m) {
    case pick::Method::Proposed: return QStringLiteral("proposed");
    case pick::Method::Ni: return QStringLiteral("ni");
    case pick::Method::Exhaustive: return QStringLiteral("optimum (exhaustive)");
  }
  return {};
}

}  // namespace pickline::widgets::style
