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
  m.get("web_root", c.web_root);
  m.get("client_queue_frames", c.client_queue_frames, IntRange{1, 1000000});
  m.get("max_command_bytes", c.max_command_bytes, IntRange{256, 64 * 1024 * 1024});
  m.get("max_waypoints_per_command", c.max_waypoints_per_command, IntRange{1, 100000});
  m.get("reply_timeout_s", c.reply_timeout_s, Range{0.01, 60.0, "s"});
  m.get("fleet_rate_hz", c.fleet_rate_hz, Range{0.1, 100.0, "Hz"});
  m.get("map_snapshot_period_s", c.map_snapshot_period_s, Range{0.1, 3600.0, "s"});
  m.get("victim_merge_distance_m", c.victim_merge_distance_m, Range{0.0, 10.0, "m"});
  m.get("status_print_period_s", c.status_print_period_s, Range{0.0, 3600.0, "s"});
  m.get("journal_path", c.journal_path);
  m.get("journal_sync", c.journal_sync);
  m.get("journal_compact_kib", c.journal_compact_kib, IntRange{4, 1 << 30});
}

}  // namespace usar::bridge
