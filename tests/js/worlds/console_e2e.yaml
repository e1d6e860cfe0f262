# The console's end-to-end test world: 20 m x 20 m, three robots placed for the
# test's steps (robot_1 in the open for a waypoint, robot_2 facing the west
# wall 2 m away to drive it into, robot_3 looking at a victim 2.8 m ahead:
# beyond the robot's own 1 m classification range, inside the operator's 3 m).
name: console_e2e
seed: 7
size_m: [20, 20]
obstacles:
  - {x: 8.0, y: 3.0, width: 0.5, height: 0.5, theta: 0}
  - {x: 12.0, y: 10.0, width: 0.5, height: 0.5, theta: 0.3}
  - {x: 6.0, y: 9.0, width: 0.5, height: 0.5, theta: 0}
  - {x: 16.0, y: 12.0, width: 0.5, height: 0.5, theta: 0}
  - {x: 10.0, y: 16.0, width: 0.5, height: 0.5, theta: 0.7}
  - {x: 4.5, y: 12.0, width: 0.5, height: 0.5, theta: 0}
  - {x: 13.0, y: 3.5, width: 0.5, height: 0.5, theta: 0}
  - {x: 17.0, y: 17.0, width: 0.5, height: 0.5, theta: 0}
  - {x: 2.5, y: 8.0, width: 0.5, height: 0.5, theta: 0}
  - {x: 9.5, y: 7.5, width: 0.5, height: 0.5, theta: 0}
voids:
  - x: 11.0
    y: 12.5
    width: 2.5
    height: 1.5
    openings: [{a: [11.0, 13.0], b: [11.0, 13.8]}]
victims:
  - {id: 1, fiducial: 101, kind: real, position: [15.0, 7.8]}
  - {id: 2, fiducial: 102, kind: negative, position: [9.0, 13.5]}
  - {id: 3, fiducial: 103, kind: real, position: [18.0, 2.5]}
  - {id: 4, fiducial: 104, kind: negative, position: [3.0, 18.0]}
robots:
  - {id: robot_1, pose: [5.0, 5.0, 0.0]}
  - {id: robot_2, pose: [2.2, 15.0, 3.14159265]}
  - {id: robot_3, pose: [15.0, 5.0, 1.57079633]}
