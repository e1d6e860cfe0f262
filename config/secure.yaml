# The default system with DDS Security (docs/security.md): every process authenticates with its
# own certificate, access is checked against the signed permissions, operator topics and alerts
# and sensor frames are encrypted, commands and the other streams signed. Make the material first:
#   ./usar security init --operators alice
extends: default
description: 3 robots, real time, DDS Security (authentication, access control, encryption)

dds:
  transport: udp          # UDP only: the protection of the shared-memory transport is not tested here
  security:
    dir: ../security      # made by ./usar security init (relative to this file: <repo>/security)
    identity: ""          # set per process by the launcher (sim, controller_K, intervention, bridge)
