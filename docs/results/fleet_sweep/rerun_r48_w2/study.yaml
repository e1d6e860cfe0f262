# The fleet sweep's failed 48-robot trial (world 2 = generator seed 4) run again, with its 3-robot trial as the
# control (its rows equal the sweep's c15_w2_blending_r3 rows). Trial ids say w1: this study has one world.
description: "Fleet sweep rerun: world seed 4 (the sweep's world 2) alone, 3 and 48 robots, the arena growing with the fleet."
coverage_levels: [0.15]
worlds_per_level: 1
candidates_per_level: 1
first_seed: 4
control_systems: [blending]
robots: [3, 48]
arena_scales_with_robots: true
duration_s: 600
sample_period_s: 60
halt_coverage_5: 1.0
halt_coverage: 1.0          # the sweep runs its full duration
parallel: 1
trial_timeout_s: 1800
operator: ../../../../trials/config/operator.yaml
profile: thesis_lockstep          # the thesis study's system (the question is where one operator saturates when robots need help)
