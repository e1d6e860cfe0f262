# The chapter-5 experiment (thesis.yaml) run on today's improved system (the
# lockstep profile: frontier goals, the quadratic obstacle fall-off, Bullet
# contact, our drive) with the same worlds, simulated operators and halting
# rules: does our autonomy alone beat the thesis's blending system? Run with
# ./usar trials --study ours.
description: "The chapter-5 experiment on today's system (frontier goals, Bullet contact): 60 trials, beside the thesis study."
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
profile: lockstep
