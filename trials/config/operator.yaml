# The trials' simulated operator (thesis 5.4): one person at the console.
# Every key is optional; these are the defaults of trials/core/operator_model.h.
operator_id: sim_operator
reaction_delay_s: 2.0             # from seeing something to acting on it
max_interactions_per_minute: 20   # ceiling on commands (accepted or not)
click_sd_m: 0.1                   # waypoint imprecision, per axis
dwell_s: 15.0                     # teleoperation: time given to one robot before the next
waypoint_spacing_m: 1.0
max_route_waypoints: 5
stuck_escape_m: 1.5               # how far an escape waypoint leads a stuck robot
gain_step: 0.5                    # blending: avoid-obstacles gain multiplied by this after repeated stucks
min_avoid_gain: 0.5
label_range_m: 3.0                # real and negative victims are told apart within this
no_progress_s: 12.0               # teleoperation: replan a robot that moved < 0.3 m in this long
grid_cell_m: 0.2                  # the operator's planning grid
inflation_m: 0.35                 # clearance kept from known obstacles when planning
decision_period_s: 0.5            # sim seconds between two looks at the console
seed: 1
