# Beyond the thesis: the same comparison under 2 further seeds per world and
# under laser range noise (./usar trials --study robustness).
description: "Robustness: the thesis comparison under seeds 2 and 3 and under 2 cm laser noise."
coverage_levels: [0.05, 0.10, 0.15, 0.20]
worlds_per_level: 5
candidates_per_level: 20
control_systems: [autonomous, teleoperated, blending]
robots: [3]
run_seeds: [2, 3]
laser_noise_sd_m: [0.0, 0.02]
duration_s: 1800
sample_period_s: 60
parallel: 2
trial_timeout_s: 900
operator: operator.yaml
profile: thesis_lockstep          # the thesis study reseeded
