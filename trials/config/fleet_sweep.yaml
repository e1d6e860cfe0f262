# Beyond the thesis: one simulated operator with 3, 6, 12 and 24 robots in
# blending mode on 15 % worlds (./usar trials --study fleet_sweep). The report
# adds a table of coverage and interactions per robot per fleet size.
description: "Fleet-size sweep: one operator, blending, 3/6/12/24 robots on 15 % worlds, 10 sim minutes."
coverage_levels: [0.15]
worlds_per_level: 2
candidates_per_level: 6
control_systems: [blending]
robots: [3, 6, 12, 24]
duration_s: 600
sample_period_s: 60
halt_coverage_5: 1.0
halt_coverage: 1.0          # the sweep runs its full duration
parallel: 2
trial_timeout_s: 900
operator: operator.yaml
profile: thesis_lockstep          # the thesis study's system (the question is where one operator saturates when robots need help)
