# The default system plus ROS 2's standard per-robot streams (RViz2, teleop nodes).
extends: default
description: default system with ROS 2 standard topics (rt/<robot>/scan, /odom, /cmd_vel, rt/tf, rt/map, rt/clock)
ros2:
  enabled: true
