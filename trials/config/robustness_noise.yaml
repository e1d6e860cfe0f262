# Beyond the thesis: the thesis study (thesis.yaml, run seed 1) with 2 cm (sd)
# laser range noise: ./usar trials --study robustness_noise. 60 trials; its
# control is the thesis study itself (same worlds and seed, no noise).
description: "Robustness to laser noise: the thesis study with 2 cm laser range noise (60 trials)."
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
laser_noise_sd_m: [0.02]
duration_s: 1800
sample_period_s: 60
halt_coverage_5: 0.85
halt_coverage: 0.80
parallel: 2
trial_timeout_s: 900
operator: operator.yaml
profile: thesis_lockstep          # the thesis study with a noisy laser
