#include "robot_controller/node/controller_convert.h"

#include "common/dds/convert.h"
#include "robot_controller/core/schema_types.h"

namespace usar::controller {

namespace msg = usar_msgs::msg::dds_;


void fill_command(const std::string& robot_id, Tick tick, SimTime stamp, const Velocity& v, msg::VelocityCommand_& out) {
  out.robot_id(robot_id);
  out.tick(tick);
  out.stamp(dds::to_msg(stamp));
  out.linear(v.linear);
  out.angular(v.angular);
}

msg::Mode_ to_msg(Mode m) {
  switch (m) {
    case Mode::kAutonomous: return msg::MODE_AUTONOMOUS;
    case Mode::kTeleoperated: return msg::MODE_TELEOPERATED;
    case Mode::kWeighted: return msg::MODE_WEIGHTED;
    case Mode::kBehaviourSwitching: return msg::MODE_BEHAVIOUR_SWITCHING;
    case Mode::kBehaviourWeighting: return msg::MODE_BEHAVIOUR_WEIGHTING;
  }
  return msg::MODE_AUTONOMOUS;
}

msg::ActionVector_ to_msg(const ActionVector& v) {
  msg::ActionVector_ m;
  m.magnitude(v.magnitude());
  m.orientation(v.orientation());
  return m;
}

namespace {

msg::ParamSpec_ to_msg(const ParamSpec& p) {
  msg::ParamSpec_ m;
  m.name(p.name);
  m.default_value(p.default_value);
  m.min(p.min);
  m.max(p.max);
  m.unit(p.unit);
  m.description(p.description);
  return m;
}

}  // namespace

void fill_status(const RobotController& core, const TickOutput& out, double sensor_age, std::uint32_t compute_us,
                 msg::RobotStatus_& s) {
  s.robot_id(core.robot_id());
  s.tick(out.tick);
  s.stamp(dds::to_msg(out.stamp));
  s.pose(dds::to_msg(out.pose));
  s.mode(to_msg(core.current_mode()));
  s.autonomy_weight(core.autonomy_weight());
  s.override_active(core.override_on());
  s.emergency_stop(core.emergency_stopped());
  // Strings are assigned into the message's own storage (no temporaries): the
  // status is filled every tick and should not allocate once warmed up.
  s.behaviour().assign(out.behaviour);
  s.fsm_state().assign(out.fsm_suspended ? "manual" : fsm_state_name(out.fsm_state));
  s.schemas().resize(static_cast<std::size_t>(out.schema_count));
  for (int i = 0; i < out.schema_count; ++i) {
    auto& so = s.schemas()[static_cast<std::size_t>(i)];
    const SchemaOutput& o = out.schemas[static_cast<std::size_t>(i)];
    so.name().assign(o.name);
    so.type().assign(o.type);
    so.gain(o.gain);
    so.vector(to_msg(o.vector));
  }
  s.autonomy(to_msg(out.autonomy));
  s.joystick(to_msg(out.joystick));
  s.waypoint(to_msg(out.waypoint));
  s.blended(to_msg(out.blended));
  s.linear(out.command.linear);
  s.angular(out.command.angular);
  s.evaluator().resize(out.notes.size());
  for (std::size_t i = 0; i < out.notes.size(); ++i) {
    auto& n = s.evaluator()[i];
    n.source().assign(source_name(out.notes[i].source));
    n.reason(out.notes[i].reason == EvaluatorReason::kTooCloseToObstacle ? msg::EVAL_TOO_CLOSE_TO_OBSTACLE
                                                                         : msg::EVAL_AWAY_FROM_OBJECT_OF_INTEREST);
    n.factor(out.notes[i].factor);
    n.applied(out.notes[i].applied);
    n.message().assign(out.notes[i].message);
  }
  const WaypointManager& wq = core.waypoint_queue();
  s.waypoints().resize(wq.size());
  for (std::size_t i = 0; i < wq.size(); ++i) s.waypoints()[i] = dds::to_point(wq.at(i));
  s.waypoint_gain(wq.gain());
  s.has_goal(out.goal.kind != GoalKind::kNone);
  s.goal(dds::to_point(out.goal.point));
  s.goal_kind().assign(goal_kind_name(out.goal.kind));
  s.stop_reason().assign(out.stop_reason);
  s.sensor_age(sensor_age);
  s.operator_input_age(core.operator_input_age(out.stamp));
  s.tick_compute_us(compute_us);
  s.map_kib(static_cast<std::uint32_t>(core.map_bytes() / 1024));
}

void fill_candidates(const RobotController& core, Tick tick, msg::VictimCandidates_& out) {
  out.robot_id(core.robot_id());
  out.tick(tick);
  const auto& tracked = core.victims().tracked();
  std::size_t n = 0;
  for (const auto& v : tracked) n += v.seen_now ? 1 : 0;
  out.candidates().resize(n);
  std::size_t k = 0;
  for (const auto& v : tracked) {
    if (!v.seen_now) continue;
    auto& c = out.candidates()[k++];
    c.position(dds::to_point(v.position));
    c.range(static_cast<float>(v.range));
    c.bearing(static_cast<float>(v.bearing));
    c.classified(dds::to_msg(v.classified));
    c.sightings(v.sightings);
  }
}

void fill_behaviours(const RobotController& core, msg::BehaviourSet_& out) {
  out.robot_id(core.robot_id());
  out.revision(core.behaviours().revision());
  out.active(core.behaviours().active_name());
  out.behaviours().clear();
  for (const auto& b : core.behaviour_configs()) {
    msg::BehaviourDef_ d;
    d.name(b.name);
    for (const auto& s : b.schemas) {
      msg::SchemaDef_ sd;
      sd.name(s.name);
      sd.type(s.type);
      sd.gain(s.gain);
      for (const auto& p : s.params.values()) {
        msg::Param_ pm;
        pm.name(p.name);
        pm.value(p.value);
        sd.params().push_back(pm);
      }
      d.schemas().push_back(sd);
    }
    out.behaviours().push_back(d);
  }
  out.schema_types().clear();
  for (const auto& t : schema_types()) {
    msg::SchemaTypeInfo_ ti;
    ti.type(t.type);
    ti.description(t.description);
    ti.params().push_back(to_msg(t.gain));
    for (const auto& p : t.params) ti.params().push_back(to_msg(p));
    out.schema_types().push_back(ti);
  }
}

void fill_map_update(const std::string& robot_id, const OccupancyGrid& grid, std::uint32_t seq, bool snapshot,
                     std::vector<std::uint32_t>& scratch_cells, std::vector<std::int8_t>& scratch_values,
                     msg::MapUpdate_& out) {
  out.source(robot_id);
  out.tick(grid.now());
  out.seq(seq);
  out.full_snapshot(snapshot);
  out.info(dds::to_msg(grid.geometry()));
  if (snapshot) {
    // The snapshot's cells move into `out` and `out`'s buffers into the scratch, and back once the
    // sample is written (return_snapshot_buffers()): the large buffers stay with the scratch (one
    // per process), not with every robot's message (docs/reliability.md, "Soak").
    grid.snapshot(scratch_cells, scratch_values);
    out.cells().swap(scratch_cells);
    out.values().swap(scratch_values);
    return;
  }
  const auto& changed = grid.changes();
  out.cells().resize(changed.size());
  out.values().resize(changed.size());
  for (std::size_t i = 0; i < changed.size(); ++i) {
    out.cells()[i] = changed[i];
    out.values()[i] = static_cast<std::int8_t>(grid.value(changed[i]));
  }
}

void return_snapshot_buffers(msg::MapUpdate_& out, std::vector<std::uint32_t>& scratch_cells,
                             std::vector<std::int8_t>& scratch_values) {
  if (!out.full_snapshot()) return;
  out.cells().swap(scratch_cells);
  out.values().swap(scratch_values);
}

void fill_reply(const std::string& command_id, const std::string& operator_id, const char* kind,
                const std::string& robot_id, const CommandResult& r, SimTime stamp, msg::CommandReply_& out) {
  out.command_id(command_id);
  out.operator_id(operator_id);
  out.command_kind(kind);
  out.robot_id(robot_id);
  out.status(r.accepted ? msg::REPLY_ACCEPTED : msg::REPLY_REJECTED);
  out.reason(r.reason);
  out.detail(r.detail);
  out.stamp(dds::to_msg(stamp));
}

}  // namespace usar::controller
