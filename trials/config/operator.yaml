# The trials' simulated operator (thesis 5.4): one person at the console.
# Every key is optional; these are the defaults of trials/core/operator_model.h, except the
# options turned on in stop 23 (docs/trials.md): attend_stalled, squeeze_inflation_m,
# guide_open_worlds, guide_timeout_s (off in the model's defaults).
operator_id: sim_operator
reaction_delay_s: 2.0             # from seeing something to acting on it
max_interactions_per_minute: 20   # ceiling on commands (accepted or not)
click_sd_m: 0.1                   # waypoint imprecision, per axis
dwell_s: 15.0                     # teleoperation: time given to one robot before the next
max_leg_m: 4.0                    # a click where the route must turn, and at least every 4 m
look_around_s: 3.6                # no route anywhere new: turn the robot on the spot (one turn at 1.75 rad/s)
max_route_waypoints: 5
stuck_escape_m: 1.5               # how far an escape waypoint leads a stuck robot
escape_reverse_s: 1.0             # an escape backs the robot out with the joystick this long first
escape_timeout_s: 20.0            # an escape ends (blending: the robot is handed back) after this long at the latest
give_up_s: 60.0                   # a robot two escapes in a row did not move is left alone this long
label_range_m: 3.0                # real and negative victims are told apart within this
no_progress_s: 12.0               # teleoperation: replan a robot that moved < 0.3 m in this long
grid_cell_m: 0.2                  # the operator's planning grid (0.1 explored less in the closed-loop test: 57 / 25 % vs 61 / 31 %)
inflation_m: 0.4                  # clearance from known obstacle cells: the robot's half-diagonal (0.28 m) + a cell's (0.14),
                                  # so its corners clear an obstacle whatever its heading (stall contact forgives nothing);
                                  # 0.25 / 0.35 explored 57 / 46 % of a 5 % world in operator_loop_test, 0.4: 61 %
camera_fov_deg: 90.0              # the searched-area layer: the robots' camera field of view ...
search_range_m: 3.0               # ... and range (victims are told apart within 3 m, thesis 4.5.1)
decision_period_s: 0.5            # sim seconds between two looks at the console
region_destinations: false        # true: routes lead to the unsearched region worth most on the whole map
                                  # (its reachable unsearched area per metre driven), not the nearest unsearched cell
attend_stalled: true              # true: teleoperation attends a robot standing still on its route (no_progress_s)
                                  # before robots that need a route
squeeze_inflation_m: 0.34         # > 0: teleoperation with no route anywhere new plans with this clearance instead
                                  # (0.34 = half-width 0.2 + a cell's half-diagonal 0.14: a gap passed head-on)
# Blending (thesis 5.4): guidance into unsearched space and behaviour tuning.
guide_idle_s: 30.0                # a robot whose camera found nothing new this long is guided
guide_period_s: 60.0              # at most one guidance route per robot per this
guide_searched_out: false         # true: also guide a robot with nothing unsearched within search_range_m along a route
guide_open_worlds: true           # true: in a world judged open (below dense_fraction), also guide a robot that added
                                  # < guide_low_yield_m2 of searched area in guide_idle_s, or is searched out, to the
                                  # unsearched region worth most that no other robot is headed for
guide_low_yield_m2: 7.1           # one camera view (90 deg x 3 m)
guide_timeout_s: 60.0             # > 0: a guidance route still queued this long after it was sent is cleared
dense_fraction: 0.12              # searched area this cluttered (obstacle cells / searched cells) is a complex world
dense_min_explored_m2: 20.0       # judged once this much is searched
dense_avoid_gain: 1.5             # complex worlds: bolder robots (thesis start values: gain 2, influence 1.28 m,
dense_avoid_influence_m: 0.9      #   noise gain 10)
dense_noise_gain: 5.0
wall_hits: 3                      # stuck alerts of one robot within 5 min that make it more careful:
careful_gain_factor: 1.5          #   its avoid gain times this,
max_avoid_gain: 4.0               #   at most this
seed: 1
