#pragma once

#include <cstddef>
#include <vector>

#include "intervention/core/intervention_service.h"

namespace usar::intervention {

/// What conflate_backlog() did to one drained batch.
struct BacklogConflation {
  std::size_t dropped = 0;  ///< superseded inputs removed
  std::size_t kept = 0;     ///< inputs left in the batch
};

/// Real time only: the service fell behind when a batch drained from the node's queue holds more
/// than `limit` inputs (at 10 Hz a robot sends about five a tick: frame, velocity command, status,
/// sim state, objects of interest). Then every periodic input that a later one in the same batch
/// supersedes is dropped: a frame, velocity command, status (per writer), sim state or object
/// list of a robot followed by another of the same kind for that robot, and every clock sample
/// but the last. What the operator or the fleet did (registry records, alert commands, fleet
/// changes, writer liveliness) is never dropped, and the order of what is kept is unchanged.
/// So a service that lags catches up in one batch of about five inputs a robot, raising its
/// alerts from the robots' newest state instead of working through seconds of old samples in a
/// queue that grows without bound. At or under `limit` (and with `limit` 0) the batch is
/// untouched. Lockstep never calls this (every tick's inputs are needed, and the sim waits).
BacklogConflation conflate_backlog(std::vector<Input>& batch, std::size_t limit);

}  // namespace usar::intervention
