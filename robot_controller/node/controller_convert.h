#pragma once

#include <usar_idl/behaviour.h>
#include <usar_idl/control.h>
#include <usar_idl/map.h>
#include <usar_idl/operator.h>
#include <usar_idl/sensors.h>
#include <usar_idl/victims.h>

#include <string>

#include "common/core/occupancy_grid.h"
#include "common/core/perception.h"
#include "robot_controller/core/controller.h"

namespace usar::controller {

// Core <-> IDL conversions of the controller node, one per message, in one place. (Operator
// commands come in through common/dds/command_convert.h, shared with the bridge.)

void fill_command(const std::string& robot_id, Tick tick, SimTime stamp, const Velocity& v,
                  usar_msgs::msg::dds_::VelocityCommand_& out);

usar_msgs::msg::dds_::Mode_ to_msg(Mode m);
usar_msgs::msg::dds_::ActionVector_ to_msg(const ActionVector& v);

/// The robot's status after a tick (or a stop), reusing the message's storage.
/// `sensor_age` and `compute_us` come from the node.
void fill_status(const RobotController& core, const TickOutput& out, double sensor_age, std::uint32_t compute_us,
                 usar_msgs::msg::dds_::RobotStatus_& s);

/// The victims seen this tick (the victim perceptual schema's list).
void fill_candidates(const RobotController& core, Tick tick, usar_msgs::msg::dds_::VictimCandidates_& out);

/// The robot's behaviour set, with every schema type's parameter ranges.
void fill_behaviours(const RobotController& core, usar_msgs::msg::dds_::BehaviourSet_& out);

/// A map update: the changed cells (or, with `snapshot`, every cell above -1) at the grid's current cycle.
/// A snapshot swaps its cells into `out` from the scratch vectors (which then hold `out`'s old
/// buffers): give them back with return_snapshot_buffers() once `out` is written.
void fill_map_update(const std::string& robot_id, const OccupancyGrid& grid, std::uint32_t seq, bool snapshot,
                     std::vector<std::uint32_t>& scratch_cells, std::vector<std::int8_t>& scratch_values,
                     usar_msgs::msg::dds_::MapUpdate_& out);
/// After a snapshot from fill_map_update() is written: its buffers go back to the scratch and
/// `out` gets its own (incremental-sized) ones again, so of every robot's messages only the
/// scratch (one per process) keeps a snapshot-sized buffer. No-op for an incremental update.
void return_snapshot_buffers(usar_msgs::msg::dds_::MapUpdate_& out, std::vector<std::uint32_t>& scratch_cells,
                             std::vector<std::int8_t>& scratch_values);

void fill_reply(const std::string& command_id, const std::string& operator_id, const char* kind,
                const std::string& robot_id, const CommandResult& r, SimTime stamp,
                usar_msgs::msg::dds_::CommandReply_& out);

}  // namespace usar::controller
