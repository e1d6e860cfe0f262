#include "hmi_bridge/config/bridge_config_yaml.h"

namespace usar::bridge {

using config::IntRange;
using config::MapReader;
using config::Range;

namespace {

void read_endpoint(MapReader& m, EndpointConfig& e) {
  m.get("enabled", e.enabled);
  m.get("host", e.host);
  m.get("port", e.port, IntRange{0, 65535});
}

}  // namespace

void read_bridge_config(MapReader& m, BridgeConfig& c) {
  if (auto f = m.map("foxglove")) read_endpoint(*f, c.foxglove);
  if (auto h = m.map("http")) read_endpoint(*h, c.http);
  if (auto a = m.map("auth")) a->get("tokens_file", c.auth.tokens_file);
  if (auto t = m.map("tls")) {
    t->get("cert_file", c.tls.cert_file);
    t->get("key_file", c.tls.key_file);
    if (c.tls.cert_file.empty() != c.tls.key_file.empty())
      t->error(c.tls.cert_file.empty() ? "cert_file" : "key_file",
               "TLS needs both cert_file and key_file (PEM), or neither");
  }
  m.get("web_root", c.web_root);
  m.get("client_queue_frames", c.client_queue_frames, IntRange{1, 1000000});
  m.get("max_command_bytes", c.max_command_bytes, IntRange{256, 64 * 1024 * 1024});
  m.get("max_waypoints_per_command", c.max_waypoints_per_command, IntRange{1, 100000});
  m.get("reply_timeout_s", c.reply_timeout_s, Range{0.01, 60.0, "s"});
  m.get("command_ids", c.command_ids, IntRange{1, 100000000});
  m.get("verdicts_per_operator", c.verdicts_per_operator, IntRange{1, 100000000});
  m.get("fleet_rate_hz", c.fleet_rate_hz, Range{0.1, 100.0, "Hz"});
  m.get("map_snapshot_period_s", c.map_snapshot_period_s, Range{0.1, 3600.0, "s"});
  m.get("victim_merge_distance_m", c.victim_merge_distance_m, Range{0.0, 10.0, "m"});
  m.get("status_print_period_s", c.status_print_period_s, Range{0.0, 3600.0, "s"});
  if (auto r = m.map("rate_limit")) {
    r->get("enabled", c.rate_limit.enabled);
    r->get("commands_per_s", c.rate_limit.commands_per_s, Range{0.1, 1e6, "commands/s"});
    r->get("burst", c.rate_limit.burst, Range{1.0, 1e6, "commands"});
    r->get("refusal_report_s", c.rate_limit.refusal_report_s, Range{0.01, 3600.0, "s"});
  }
  if (auto a = m.map("searched")) {
    a->get("cell_m", c.searched.cell_m, Range{0.01, 10.0, "m"});
    a->get("camera_fov_deg", c.searched.camera_fov_deg, Range{1.0, 360.0, "deg"});
    a->get("range_m", c.searched.range_m, Range{0.1, 100.0, "m"});
  }
  if (auto p = m.map("paths")) {
    p->get("window_s", c.paths.window_s, Range{1.0, 86400.0, "s"});
    p->get("spacing_m", c.paths.spacing_m, Range{0.0, 100.0, "m"});
    p->get("max_points", c.paths.max_points, IntRange{2, 100000});
  }
  m.get("journal_path", c.journal_path);
  m.get("journal_sync", c.journal_sync);
  m.get("journal_compact_kib", c.journal_compact_kib, IntRange{4, 1 << 30});
}

}  // namespace usar::bridge
