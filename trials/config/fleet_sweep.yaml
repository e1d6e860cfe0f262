# Beyond the thesis (issue 22, item 7): where one operator saturates. One
# simulated operator with 3, 6, 12, 24 and 48 robots in blending mode on 15 %
# worlds, on the thesis's system, where robots do need help
# (./usar trials --study fleet_sweep). The arena grows with the fleet: at f
# times the first size's robots it has f times the area (20 x 20 m at 3
# robots, 80 x 80 m at 48), victims and voids, so every robot has as much to
# search at every size and what changes is the operator's share of attention.
# The report adds, per fleet size, coverage and interactions per robot, how long
# stuck and confused alerts wait for the operator, and neglect time.
description: "Fleet-size sweep: one operator, blending, 3/6/12/24/48 robots on 15 % worlds whose area grows with the fleet, 10 sim minutes."
coverage_levels: [0.15]
worlds_per_level: 2
candidates_per_level: 6
control_systems: [blending]
robots: [3, 6, 12, 24, 48]
arena_scales_with_robots: true
duration_s: 600
sample_period_s: 60
halt_coverage_5: 1.0
halt_coverage: 1.0          # the sweep runs its full duration
parallel: 2
trial_timeout_s: 1800
operator: operator.yaml
profile: thesis_lockstep          # the thesis study's system (the question is where one operator saturates when robots need help)
