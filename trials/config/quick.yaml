# The CI subset (./usar trials --quick): one 10 % world, the three control
# systems, 3 minutes of sim time each, on the thesis study's system. Exercises the whole pipeline (worlds,
# processes, operator, metrics, tables, plots, report) in well under 3 minutes.
description: "Quick subset for CI: one 10 % world, three control systems, 3 sim minutes each."
coverage_levels: [0.10]
worlds_per_level: 1
candidates_per_level: 3
control_systems: [autonomous, teleoperated, blending]
robots: [3]
duration_s: 180
sample_period_s: 60
parallel: 2
trial_timeout_s: 150
operator: operator.yaml
profile: thesis_lockstep          # the system of the default study (thesis.yaml)
