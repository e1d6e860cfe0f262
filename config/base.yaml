# Base profile: every profile extends this (directly or through another).
# It spells out the defaults that matter most; every key is documented in
# docs/configuration.md. Values here equal the built-in defaults unless noted.
description: base settings shared by all profiles

dds:
  domain: 0
  transport: udp          # udp | shm | udp+shm  (UDP by default: a restarted peer over shared memory can stay matched yet deaf in Fast DDS 2.9.1)
  interfaces: []          # IPv4 whitelist; empty = all interfaces
  socket_buffer_bytes: 4194304  # UDP send/receive buffers; capped by net.core.rmem_max/wmem_max
  discovery:
    mode: multicast       # multicast | server (Discovery Server list below)
    servers: []           # e.g. ["127.0.0.1:11811"]; entry i is `fastdds discovery -i i`
    lease_s: 2.5          # a dead host is noticed within this (< 3 s)
    announce_s: 0.5

qos:                      # one entry per QoS role (common/core/dds_config.h); deadlines in sim seconds
  sensor:  {reliability: best_effort, durability: volatile, history: 1, deadline_s: 0.3}
  command: {reliability: reliable, durability: volatile, history: 1, deadline_s: 0.3}
  state:   {reliability: reliable, durability: volatile, history: 1, liveliness: manual_by_topic, lease_s: 1.0}
  alert:   {reliability: reliable, durability: transient_local, history: 1}
  config:  {reliability: reliable, durability: transient_local, history: 1}

world:
  source: generate        # generate | file
  generator:
    seed: 1
    width_m: 20
    height_m: 20
    obstacle_coverage: 0.10
    max_voids: 20
    real_victims: 10
    negative_victims: 5
    robots: 3
  camera_occluded_by_obstacles: true

sim:
  clock:
    mode: real_time       # real_time | lockstep
    speed: 1.0
    tick_s: 0.1
  command_timeout_s: 0.3

controller:
  active_behaviour: explore
  mediator:
    mode: weighted
    autonomy_weight: 0.5

hmi:
  foxglove: {enabled: true, host: 127.0.0.1, port: 8765}
  http: {enabled: true, host: 127.0.0.1, port: 8080}

ros2:
  enabled: false
