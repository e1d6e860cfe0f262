# The default system on a network without multicast: every process uses a Fast
# DDS Discovery Server (start it with `fastdds discovery -i 0 -l 127.0.0.1 -p 11811`,
# or `docker compose --profile discovery up`). Replace the address for other hosts.
extends: default
description: default system with a Fast DDS Discovery Server instead of multicast discovery
dds:
  discovery:
    mode: server
    servers: ["127.0.0.1:11811"]
