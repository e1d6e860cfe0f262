# Beyond the thesis: the thesis study (thesis.yaml) under run seed 2, so that
# its findings can be checked against a reseed (issue 22, item 4):
# ./usar trials --study robustness. 60 trials. Without laser noise (and with
# odometry drift off) the seed changes nothing in the sim: it seeds the
# simulated operator (click noise), so autonomous trials should equal seed 1's.
# Laser noise is a separate study (robustness_noise.yaml), not run with this one.
description: "Robustness: the thesis study under run seed 2 (60 trials)."
coverage_levels: [0.05, 0.10, 0.15, 0.20]
worlds_per_level: 5
candidates_per_level: 20
first_seed: 1
selection_band: 2
control_systems: [autonomous, teleoperated, blending]
robots: [3]
real_victims: 10
negative_victims: 5
run_seeds: [2]
laser_noise_sd_m: [0.0]
duration_s: 1800
sample_period_s: 60
halt_coverage_5: 0.85
halt_coverage: 0.80
parallel: 2
trial_timeout_s: 900
operator: operator.yaml
profile: thesis_lockstep          # the thesis study reseeded
