# The thesis's system (Wegner 2003), as faithfully as the text allows: the
# fidelity configuration of issue 22, kept beside today's improved system.
# Every choice, with the thesis's words and why: docs/trials.md, "Thesis
# fidelity". Run it live with `./usar launch thesis`; the chapter-5 study runs
# it in lockstep (thesis_lockstep.yaml, `./usar trials`).
extends: base
description: "the thesis's system: its four-schema explore behaviour and gains, no frontier goals, Stage-like stall on contact"

world:
  # 5.3.1 / Table 5.2: obstacles are "laser-visible, camera-invisible": Stage's
  # blob finder sees victims through obstacles.
  camera_occluded_by_obstacles: false

sim:
  # Player/Stage's position models stall on contact: a robot whose move would
  # touch an obstacle does not move (no sliding along it) until a command
  # leads to a free pose. That is how the thesis's reactive robots got stuck
  # against walls and in openings too small for them (5.6).
  contact: stall

controller:
  # 5.4: "an explore behavior that consists of four motor schemas move-ahead,
  # noise, move-to-goal and avoid-static-obstacles", with these starting
  # values, unchanged throughout the autonomous trials.
  behaviours:
    explore:
      schemas:
        noise: {type: noise, gain: 10, params: {persistence: 100}}
        move_ahead: {type: move_ahead, gain: 30}
        # Eq. 4.4 gives each obstacle vector a magnitude of 1 - 1/d^2. With d
        # in the unit the thesis used for the influence (1280: millimetres,
        # as Player reports laser ranges), 1/d^2 is below 1e-6 for any return
        # beyond 1 mm, so each return inside the influence pushes with
        # magnitude 1 whatever its distance: a flat fall-off, which is
        # safety_margin = influence here (magnitude 1 up to the influence, 0
        # beyond). The avoidance still grows as the robot closes in, because a
        # nearer wall puts more laser returns inside the influence.
        avoid_static_obstacles:
          type: avoid_static_obstacles
          gain: 2
          params: {influence: 1.28, safety_margin: 1.28, exponent: 1}
        move_to_goal: {type: move_to_goal, gain: 80}
  drive:
    # 4.6: a behaviour's vector "describes the direction and speed that the
    # action should execute": speed from the magnitude, the orientation only
    # turns. Ours slows for turns and turns in place for vectors behind; the
    # thesis's robot drives on while it turns, so avoidance of a wall right
    # ahead (a large vector pointing back) can run it into that wall (5.6).
    speed: magnitude
  explore:
    # The thesis's robot has no goal while exploring: move-to-goal points at
    # an object of interest (or the operator's waypoint), and otherwise the
    # robot wanders (move-ahead plus noise). No frontier goals.
    frontiers: false
