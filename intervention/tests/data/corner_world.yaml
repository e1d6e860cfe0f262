# Test world for the intervention service: an empty 8 m x 8 m arena.
# robot_1 faces the north-east corner (driven forward it wedges there),
# robot_2 has room to turn in place, robot_3 can drive past the beacon of
# victim 1 (fiducial 7) and back.
name: corner
seed: 0
size_m: [8, 8]
obstacles: []
voids: []
victims:
  - {id: 1, fiducial: 7, kind: real, position: [4.0, 1.0]}
robots:
  - {id: robot_1, pose: [6.9, 6.9, 0.785398163]}
  - {id: robot_2, pose: [2.0, 6.0, 0.0]}
  - {id: robot_3, pose: [1.0, 2.5, 0.0]}
