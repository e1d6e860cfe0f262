#include "trials/core/view_digest.h"

#include "hmi_bridge/core/json_commands.h"

namespace usar::trials {

namespace {

void add(lockstep::Digest& d, const Vec2& p) { d.add(p.x()).add(p.y()); }

}  // namespace

void digest_view(lockstep::DigestLog& log, Tick tick, const OperatorView& v, const std::string& attended) {
  if (!log.on()) return;
  std::string online;
  lockstep::Digest on;
  for (const auto& r : v.robots) {
    lockstep::Digest d;
    d.add(r.pose.x).add(r.pose.y).add(r.pose.theta).add(static_cast<std::uint64_t>(r.waypoints.size()));
    for (const auto& w : r.waypoints) add(d, w);
    log.record(tick, "view.status:" + r.robot_id, d.value(),
               std::to_string(r.waypoints.size()) + " waypoint(s)");
    on.add(r.robot_id).add(r.online);
    if (r.online) online += (online.empty() ? "" : ",") + r.robot_id;
  }
  log.record(tick, "view.online", on.value(), online.empty() ? "none" : online);
  lockstep::Digest alerts;
  for (const auto& a : v.open_alerts)
    alerts.add(a.id).add(a.robot_id).add(a.kind).add(a.severity).add(a.acknowledged).add(a.raised_at.ns);
  log.record(tick, "view.alerts", alerts.value(), std::to_string(v.open_alerts.size()) + " open");
  lockstep::Digest victims;
  std::string labels;
  for (const auto& x : v.victims) {
    victims.add(x.id).add(static_cast<int>(x.label));
    add(victims, x.position);
    labels += (labels.empty() ? "" : ",") + std::to_string(x.id) + ":" + std::to_string(static_cast<int>(x.label));
  }
  log.record(tick, "view.victims", victims.value(), labels.empty() ? "none" : labels);
  lockstep::Digest map;
  for (const auto& c : v.obstacles) add(map, c);
  log.record(tick, "view.map", map.value(), std::to_string(v.obstacles.size()) + " cell(s)");
  lockstep::Digest camera;
  camera.add(attended);
  for (const auto& b : v.attended_blobs)
    camera.add(static_cast<int>(b.colour)).add(b.bearing).add(b.range).add(b.angular_width).add(b.angular_height);
  log.record(tick, "view.camera", camera.value(), attended + ": " + std::to_string(v.attended_blobs.size()) + " blob(s)");
}

void digest_commands(lockstep::DigestLog& log, Tick tick, const std::vector<bridge::OperatorCommand>& commands) {
  if (!log.on()) return;
  lockstep::Digest d;
  std::string kinds;
  for (const auto& c : commands) {
    d.add(bridge::operator_command_json(c).dump());
    kinds += (kinds.empty() ? "" : ",") + std::string(bridge::kind_name(bridge::kind_of(c))) + ">" +
             bridge::header(c).robot_id;
  }
  log.record(tick, "commands", d.value(), kinds.empty() ? "none" : kinds);
}

}  // namespace usar::trials
