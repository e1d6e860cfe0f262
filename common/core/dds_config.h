#pragma once

#include <string>
#include <vector>

namespace usar {

// Plain descriptions of how a process joins DDS and which QoS each role gets.
// Loaded from the profile (system/profile), turned into Fast DDS QoS in exactly
// one place (common/dds/qos.cpp). No middleware types here.

enum class Transport { kUdp, kShm, kUdpShm };
enum class DiscoveryMode { kMulticast, kServer };

struct DiscoveryConfig {
  DiscoveryMode mode = DiscoveryMode::kMulticast;
  /// Discovery Server locators "host:port"; entry i is server id i
  /// (`fastdds discovery -i i -l host -p port`). Used when mode = server.
  std::vector<std::string> servers;
  /// Unicast peers "host" or "host:port" added to multicast discovery (networks
  /// where multicast is partial). Empty = multicast only.
  std::vector<std::string> initial_peers;
  /// A participant not heard from for this long is dropped (s). With the
  /// announcement period below, a dead host is noticed within lease_s.
  double lease_s = 3.0;
  double announce_s = 1.0;
};

/// How reliable writers send periodic heartbeats: the messages that tell a
/// reader what it may have missed, and that it answers with an acknowledgement.
struct HeartbeatConfig {
  /// Periodic heartbeat, wall seconds (Fast DDS's default 3 s). For roles
  /// without piggybacked heartbeats (QosRole::heartbeat_piggyback) it bounds
  /// how long a lost sample waits for its repair, and how long a writer waits
  /// to learn that its last samples arrived.
  double period_s = 3.0;
};

/// DDS Security (the `secure` profile, docs/security.md): authentication (PKI-DH), access
/// control and AES-GCM protection with the material `./usar security init` makes.
struct SecurityConfig {
  /// The directory `./usar security init` made (ca/, identities/, governance.p7s,
  /// permissions.p7s); empty = DDS Security off.
  std::string dir;
  /// This process's identity: a folder of `dir`/identities. The launcher sets it per process
  /// (sim, controller_K, intervention, bridge, launcher); other programs pass --set.
  std::string identity;
  /// A service whose handshake with a peer that announced an identity has neither ended in
  /// authentication nor in refusal this long after discovering it exits to be restarted with a
  /// new participant (Fast DDS 2.9.1's handshake stall, docs/security.md); the sim only logs it.
  /// Wall seconds; 0 = off.
  double handshake_timeout_s = 0.0;
  /// GUID prefixes of peers whose stalls this service ignores (logged once each): the launcher
  /// sets it for a peer past launch.restart.max_handshake_restarts with this service.
  std::vector<std::string> handshake_ignore;
  /// Where a service exiting for a stalled handshake writes that peer's GUID prefix and name
  /// (the launcher sets it, and reads it to bound the restarts per peer); empty = nowhere.
  std::string handshake_report;

  bool enabled() const { return !dir.empty(); }
};

struct DdsConfig {
  int domain = 0;
  Transport transport = Transport::kUdp;
  /// Network interface whitelist (IPv4 addresses); empty = every interface.
  std::vector<std::string> interfaces;
  /// UDP socket send and receive buffers (bytes; 0 = the system default).
  /// The system default (~208 KiB) loses datagrams when a burst from 100
  /// robots arrives faster than a reader drains it; each loss costs a
  /// reliable repair (a heartbeat period) or a best-effort sample. The kernel
  /// caps the request at net.core.rmem_max / wmem_max (docs/deployment.md).
  int socket_buffer_bytes = 4 * 1024 * 1024;
  HeartbeatConfig heartbeat;
  DiscoveryConfig discovery;
  SecurityConfig security;
};

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };
enum class Liveliness { kAutomatic, kManualByTopic };

/// One QoS role. Deadlines are in seconds of *sim* time; the DDS layer divides
/// them by the speed factor in real-time mode and turns them off in lockstep.
struct QosRole {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  int history_depth = 1;      ///< KEEP_LAST depth, per instance
  double deadline_s = 0.0;    ///< 0 = no deadline
  Liveliness liveliness = Liveliness::kAutomatic;
  double lease_s = 0.0;       ///< liveliness lease in wall seconds; 0 = infinite
  /// Most instances (robots, alerts, victims) a reader or writer keeps; 0 =
  /// unlimited. Fast DDS 2.9's own default is 10, which would silently cap
  /// every keyed topic at ten robots, so it is always set explicitly.
  int max_instances = 0;
  /// Reliable writers send a heartbeat with (almost) every sample, Fast DDS's
  /// default: a lost sample is repaired at once, and a new reader starts at
  /// once, but every reader answers every sample with an acknowledgement,
  /// which doubles the messages and wake-ups per sample. Off, only the
  /// periodic heartbeat (DdsConfig::heartbeat) remains; plain RTPS either way.
  bool heartbeat_piggyback = true;
  /// The histories' payload buffers. false: a pool whose buffers are reused and grown to the
  /// largest sample each held, never shrunk (Fast DDS PREALLOCATED_WITH_REALLOC). true: each
  /// sample's buffer allocated at its size and freed once the sample leaves the history
  /// (DYNAMIC_RESERVE), for roles whose samples grow without bound in a run (map snapshots grow
  /// with the map): with a pool, every buffer of a 64-deep history ends at the largest snapshot.
  bool payloads_on_demand = false;
};

enum class Role { kSensor, kCommand, kOperator, kReply, kState, kMap, kAlert, kConfig, kClock, kRosOut, kRosIn };

/// Role name as written in profiles ("sensor", ...).
const char* role_name(Role r);

struct QosRoles {
  QosRole sensor{Reliability::kBestEffort, Durability::kVolatile, 1, 0.3, Liveliness::kAutomatic, 0.0};
  QosRole command{Reliability::kReliable, Durability::kVolatile, 1, 0.3, Liveliness::kAutomatic, 0.0};
  QosRole operator_command{Reliability::kReliable, Durability::kVolatile, 64, 0.0, Liveliness::kAutomatic, 0.0};
  /// Verdicts, keyed by operator (CommandReply_.operator_id): durable, so a reader that matches
  /// after its operator's reply was written still gets it (docs/operator-api.md, "Replies").
  QosRole reply{Reliability::kReliable, Durability::kTransientLocal, 64, 0.0, Liveliness::kAutomatic, 0.0};
  QosRole state{Reliability::kReliable, Durability::kVolatile, 1, 0.0, Liveliness::kManualByTopic, 1.0};
  QosRole map{Reliability::kReliable, Durability::kVolatile, 64, 0.0, Liveliness::kAutomatic, 0.0, 0, true, true};
  QosRole alert{Reliability::kReliable, Durability::kTransientLocal, 1, 0.0, Liveliness::kAutomatic, 0.0};
  QosRole config{Reliability::kReliable, Durability::kTransientLocal, 1, 0.0, Liveliness::kAutomatic, 0.0};
  QosRole clock{Reliability::kBestEffort, Durability::kVolatile, 1, 0.0, Liveliness::kAutomatic, 0.0};
  /// ROS 2 standard streams we publish: a reliable writer matches both reliable
  /// and best-effort readers (RViz2, nav2, rclcpp's clock subscription).
  QosRole ros_out{Reliability::kReliable, Durability::kVolatile, 5, 0.0, Liveliness::kAutomatic, 0.0};
  /// ROS 2 streams we read (teleop, goal pose): a best-effort reader matches any writer.
  QosRole ros_in{Reliability::kBestEffort, Durability::kVolatile, 10, 0.0, Liveliness::kAutomatic, 0.0};

  const QosRole& get(Role r) const;
  QosRole& get(Role r);
};

/// How sim-time QoS values map to wall time for this run.
struct TimeScale {
  bool lockstep = false;
  double speed = 1.0;  ///< real-time speed factor (sim s per wall s)
};

}  // namespace usar
