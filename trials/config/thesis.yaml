# The thesis's chapter-5 experiment (5.3-5.5): 5 worlds at each of 5, 10, 15
# and 20 % obstacle coverage, chosen from 20 generated as in 5.3.3; 3 robots,
# 10 real and 5 negative victims; autonomous, teleoperated and blending on
# every world: 60 trials of up to 30 sim minutes, halting at 85 % coverage (5 %
# worlds) or 80 % (others), on the thesis's system (config/thesis.yaml: its
# gains, no frontier goals, stall on contact, the thesis's drive). Run with
# ./usar trials; today's system on the same experiment: --study ours.
description: "The thesis's chapter-5 experiment: 60 trials (4 coverage levels x 5 worlds x 3 control systems)."
coverage_levels: [0.05, 0.10, 0.15, 0.20]
worlds_per_level: 5
candidates_per_level: 20
first_seed: 1
selection_band: 2
control_systems: [autonomous, teleoperated, blending]
robots: [3]
real_victims: 10
negative_victims: 5
run_seeds: [1]
laser_noise_sd_m: [0.0]
duration_s: 1800
sample_period_s: 60
halt_coverage_5: 0.85
halt_coverage: 0.80
parallel: 2
trial_timeout_s: 900
operator: operator.yaml
profile: thesis_lockstep
