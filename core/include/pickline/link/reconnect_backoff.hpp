#pragma once
//! \file Reconnect schedule of a link: exponential backoff with a cap. Pure: the transport asks
//! for the delay of attempt n and keeps its own timer (app/link TcpLink, ModbusEncoderLink).

#include "pickline/common/validation.hpp"

namespace pickline::link {

//! delay(n) = min(initial_delay * factor^n, max_delay) for the n-th reconnect attempt (0-based).
struct ReconnectBackoff {
  bool enabled{true};         //!< reconnect at all after a lost or refused connection
  double initial_delay{0.2};  //!< delay before the first reconnect attempt [s], in [0.001, 3600]
  double factor{2.0};         //!< growth per attempt [-], in [1, 10]
  double max_delay{5.0};      //!< cap [s], in [initial_delay, 3600]
  int max_attempts{0};        //!< attempts before giving up (0 = never give up), in [0, 1e6]

  [[nodiscard]] Validation validate() const;
  //! Delay before attempt `attempt` (0-based) [s].
  [[nodiscard]] double delay(int attempt) const noexcept;
  //! True when `attempts_made` attempts have used up the budget.
  [[nodiscard]] bool exhausted(int attempts_made) const noexcept;
  bool operator==(const ReconnectBackoff&) const = default;
};

}  // namespace pickline::link
