#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/core/geometry.h"
#include "common/core/perception.h"
#include "common/core/rng.h"
#include "common/core/sim_time.h"
#include "common/core/victims.h"
#include "hmi_bridge/core/commands.h"
#include "trials/core/as_of_history.h"
#include "trials/core/operator_load.h"
#include "trials/core/operator_stats.h"
#include "trials/core/planner.h"

namespace usar::trials {

// The simulated operator of the trials (thesis 5.4): a model of one person at
// the console. It sees only what the console shows (the fleet's merged map and
// searched area, robot poses and queued waypoints, alerts, the registry's
// victims, and the camera blobs of the robot it attends, with colours true only
// within 3 m) and acts only through the operator API, within human limits: one
// robot at a time, a reaction delay, a ceiling on interactions per minute,
// imprecise clicks (docs/trials.md, "The simulated operator", says where each
// limit's value comes from).

enum class Policy {
  /// Drives every robot by waypoints: routes through space it has seen free,
  /// with clearance, to the nearest unsearched frontier; attends the robot that
  /// needs a route most; re-plans a robot that makes no progress.
  kTeleoperated,
  /// Leaves robots autonomous; answers every stuck and confused alert (takes the
  /// robot over, backs it out with the joystick, routes it clear, hands it back);
  /// guides robots that find nothing new towards unsearched space; makes robots
  /// bolder in cluttered worlds and more careful when one keeps hitting walls
  /// (5.4); confirms victims.
  kBlending
};

struct OperatorProfile {
  Policy policy = Policy::kBlending;
  std::string operator_id = "sim_operator";
  double reaction_delay_s = 2.0;        ///< from seeing something to acting on it
  int max_interactions_per_minute = 20; ///< ceiling on accepted-or-not commands
  double click_sd_m = 0.1;              ///< waypoint imprecision (Gaussian, per axis)
  double dwell_s = 15.0;                ///< time given to one robot before looking at the next
  double max_leg_m = 4.0;               ///< the longest straight leg between two clicked waypoints
  int max_route_waypoints = 5;
  double look_around_s = 3.6;           ///< no route found: the robot is turned on the spot this long to look
  double stuck_escape_m = 1.5;          ///< how far an escape route leads a stuck robot
  double escape_reverse_s = 1.0;        ///< an escape first backs the robot out with the joystick this long
  double escape_timeout_s = 20.0;       ///< an escape ends (a blending one hands the robot back) after this long at the latest
  double give_up_s = 60.0;              ///< a robot two escapes in a row could not move is left alone this long
  double label_range_m = 3.0;           ///< the operator tells real from negative within this
  double no_progress_s = 12.0;          ///< a robot with waypoints that moved < 0.3 m in this long is helped
  double grid_cell_m = 0.2;             ///< resolution of the operator's planning grid
  double inflation_m = 0.4;             ///< clearance kept from known obstacles' cells when planning and clicking
  double camera_fov_deg = 90.0;         ///< the searched-area layer: the robots' camera field of view
  double search_range_m = 3.0;          ///< ... and range (victims are told apart within 3 m)
  double decision_period_s = 0.5;       ///< sim seconds between two looks at the console
  /// Routes (teleoperation's, blending's guidance and confused answers) lead to the frontier
  /// region worth most on the whole map (OperatorGrid::path_to_best_region()), not to the nearest
  /// unsearched cell.
  bool region_destinations = false;
  /// Teleoperation: a robot whose route has made no progress for no_progress_s (it stands still
  /// with waypoints queued) is the one attended next, before robots that need a route.
  bool attend_stalled = false;
  /// Teleoperation: with no route anywhere new at inflation_m, plan with this clearance (m; 0 =
  /// never): the robot's half-width (0.2 m) and a cell's half-diagonal (0.14 m) let it pass a gap
  /// head-on that the full clearance (any heading) does not.
  double squeeze_inflation_m = 0.0;
  // Blending: guidance and behaviour tuning (5.4).
  double guide_idle_s = 30.0;           ///< a robot whose camera found nothing new this long is guided
  double guide_period_s = 60.0;         ///< at most one guidance route per robot per this
  /// Also guide a robot whose neighbourhood is searched out: no unsearched cell within
  /// search_range_m of it along a route through seen-free space.
  bool guide_searched_out = false;
  /// In a world the operator judges open (dense_min_explored_m2 searched, fewer than dense_fraction
  /// of its cells obstacles), also guide a robot whose camera added less than guide_low_yield_m2 of
  /// searched area in the last guide_idle_s, or whose neighbourhood is searched out, to the unsearched
  /// region worth most that no other robot is headed for (5.4: the operator steered robots towards
  /// unexplored areas; in complex worlds it relies on the alerts, since a route into the gap a region
  /// opens on is where the thesis's drive stalls).
  bool guide_open_worlds = false;
  double guide_low_yield_m2 = 7.1;      ///< one camera view (90 deg x 3 m)
  /// A guidance route still queued this long after it was sent is taken back (cleared): the robot
  /// has not got there (the destination may lie behind what the map does not show yet). 0 = never.
  double guide_timeout_s = 0.0;
  double dense_fraction = 0.12;         ///< explored area this cluttered (obstacle cells / searched cells) is "complex"
  double dense_min_explored_m2 = 20.0;  ///< judged once this much is searched
  double dense_avoid_gain = 1.5;        ///< complex worlds: avoid-static-obstacles gain (thesis start: 2)
  double dense_avoid_influence_m = 0.9; ///< ... influence (thesis start: 1.28 m)
  double dense_noise_gain = 5.0;        ///< ... noise gain (thesis start: 10)
  int wall_hits = 3;                    ///< stuck alerts of one robot within 5 min that make it more careful
  double careful_gain_factor = 1.5;     ///< its avoid gain is multiplied by this (at most max_avoid_gain)
  double max_avoid_gain = 4.0;
  std::uint64_t seed = 1;
};

struct RobotView {
  std::string robot_id;
  Pose2D pose;
  std::vector<Vec2> waypoints;
  bool online = true;
};

struct AlertView {
  std::uint64_t id = 0;
  std::string robot_id;
  std::string kind;      ///< stuck, confused, victim_spotted, controller_offline, safe_stop, operator_neglect
  int severity = 1;      ///< 0 info, 1 warning, 2 critical
  bool acknowledged = false;
  SimTime raised_at;     ///< when the intervention service raised it (sim time)
};

struct VictimView {
  std::uint32_t id = 0;
  Vec2 position;
  VictimLabel label = VictimLabel::kUnknown;
};

struct OperatorView {
  SimTime now;
  std::vector<RobotView> robots;
  std::vector<AlertView> open_alerts;
  std::vector<VictimView> victims;
  std::vector<Blob> attended_blobs;  ///< the attended robot's camera (what the vision panel shows)
  std::vector<Vec2> obstacles;       ///< centres of the merged map's grey and black cells
  double arena_width = 20.0;
  double arena_height = 20.0;
};

class SimulatedOperator {
 public:
  SimulatedOperator(OperatorProfile profile, std::vector<std::string> robot_ids);

  /// One decision: the commands to send now (possibly none). Deterministic for a profile seed and view sequence.
  std::vector<bridge::OperatorCommand> decide(const OperatorView& view);

  /// The robot whose camera the operator watches.
  const std::string& attended() const { return attended_; }
  std::uint64_t commands_sent() const { return sent_; }
  /// Commands decided (returned by decide()) at looks at or before `trial_end` (all of them
  /// without one): what a trial counts, whatever the operator did in the ticks the system ran on
  /// after the end.
  std::uint64_t commands_decided(std::optional<SimTime> trial_end) const;
  /// What the operator did so far (median_free_s over the robots freed so far; the alert waits
  /// and neglect stretches up to its latest look).
  OperatorActivity activity() const;
  /// The same as of `trial_end`, the trial runner's end: the counters as they were after the last
  /// look at or before it, and the load summary (alert waits, neglect) closed there, whether the last look came after it (the system runs on for a tick or two until it is
  /// stopped, a different number in each run) or before it (an operator stopped before it looked at
  /// the end tick): the figures are those of the trial's end in every run. The runner stops the
  /// system only once every decision up to the end was made (TrialRunner::wait_past_end).
  OperatorActivity activity(std::optional<SimTime> trial_end) const;
  /// The operator's searched-area and obstacle knowledge (tests, diagnostics).
  const OperatorGrid& grid() const { return grid_; }

 private:
  /// A robot being freed: taken over (blending), backed out with the joystick,
  /// routed clear, handed back (blending).
  struct Escape {
    SimTime started;
    SimTime reverse_until;
    Vec2 from;              ///< where the robot was when the escape started
    bool pulled = false;    ///< the joystick has been pulled back
    bool routed = false;
    bool takeover = false;  ///< blending: the mode was set to teleoperated and must be handed back
  };
  /// Teleoperation: turning a robot on the spot with the joystick to look
  /// around, when no route through seen-free space leads anywhere new.
  struct LookAround {
    bool started = false;
    SimTime until;
  };

  /// decide() without the load measurement.
  std::vector<bridge::OperatorCommand> decide_commands(const OperatorView& view);
  bool budget_left(SimTime now) const;
  void spend(SimTime now, std::vector<bridge::OperatorCommand>& out, bridge::OperatorCommand c);
  /// Sends a command that continues one already counted (a joystick held: one
  /// gesture, sent again at every look within its timeout), outside the ceiling.
  void hold(std::vector<bridge::OperatorCommand>& out, bridge::OperatorCommand c);
  bridge::CommandHeader header(const std::string& robot);
  const RobotView* robot(const OperatorView& v, const std::string& id) const;
  bool noticed(const OperatorView& v, std::uint64_t alert_id) const;
  bool given_up(const OperatorView& v, const std::string& robot) const;
  bool no_progress(const OperatorView& v, const RobotView& r) const;
  void update_knowledge(const OperatorView& v);
  void choose_attention(const OperatorView& v, std::vector<bridge::OperatorCommand>& out);
  std::string teleop_next(const OperatorView& v) const;
  /// Each noticed, unanswered alert of robot `r` (victim alerts excepted: labelling answers them): marked
  /// answered, `act` on it, acknowledged; stops when the interaction budget is spent.
  void answer_alerts(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out,
                     const std::function<void(const AlertView&)>& act);
  /// A stuck alert on a robot not being freed already and not given up on.
  bool may_escape(const OperatorView& v, const AlertView& a, const RobotView& r) const;
  void act_teleoperated(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out);
  void act_blending(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out);
  void tune_blending(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out);
  void set_param(const OperatorView& v, const std::string& robot, const char* schema, const char* param, double value,
                 std::vector<bridge::OperatorCommand>& out);
  void start_escape(const OperatorView& v, const RobotView& r, bool takeover, std::vector<bridge::OperatorCommand>& out);
  /// Advances a robot's escape; true while it still holds the operator's attention.
  bool run_escape(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out);
  /// Advances a robot's look-around; true while it still turns.
  bool run_look(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out);
  void label_visible_victims(const OperatorView& v, const RobotView& r, std::vector<bridge::OperatorCommand>& out);
  /// Route from `r` to unsearched space at least `min_distance` away: the nearest frontier, or
  /// with region_destinations the region worth most that no other robot is headed for.
  std::vector<Vec2> route_to_unsearched(const OperatorView& v, const RobotView& r, double min_distance) const;
  /// Route from `r` to the frontier region worth most that no other robot is headed for.
  std::vector<Vec2> route_to_best_region(const OperatorView& v, const RobotView& r, double min_distance) const;
  /// Nothing unsearched within search_range_m of `r` along a route through seen-free space.
  bool searched_out(const RobotView& r) const;
  /// The world judged from the map: enough searched, and fewer than dense_fraction of it obstacles.
  bool open_world() const;
  /// Blending, open worlds: `r` added less than guide_low_yield_m2 of searched area in the last
  /// guide_idle_s (watched that long), or its neighbourhood is searched out.
  bool low_yield(const OperatorView& v, const RobotView& r) const;
  void send_route(const OperatorView& v, const RobotView& r, const std::vector<Vec2>& path,
                  std::vector<bridge::OperatorCommand>& out);
  /// A planner of guidance routes (route_to_unsearched, route_to_best_region).
  using Planner = std::vector<Vec2> (SimulatedOperator::*)(const OperatorView&, const RobotView&, double) const;
  /// Blending guidance: plans with `plan` (2 m at least), marks the robot guided now, and sends a
  /// non-empty route as a guidance route the robot has pending.
  void guide(const OperatorView& v, const RobotView& r, Planner plan, std::vector<bridge::OperatorCommand>& out);
  Vec2 click(const Vec2& p);

  OperatorProfile p_;
  std::vector<std::string> robots_;
  Rng rng_;
  OperatorGrid grid_;
  std::string attended_;
  SimTime attended_since_;
  std::map<std::uint64_t, SimTime> alert_seen_;  ///< when each alert was first seen
  std::set<std::uint64_t> handled_alerts_;
  std::map<std::string, std::deque<SimTime>> stucks_;   ///< blending: when each robot's stuck alerts were answered
  std::map<std::string, double> avoid_gain_;            ///< blending: the avoid gain the operator last set
  std::set<std::string> tuned_;                         ///< blending: robots made bolder for a complex world
  std::map<std::string, SimTime> last_new_view_;        ///< when each robot's camera last swept new cells
  /// Blending: the cells each robot's camera added at each look within the last guide_idle_s.
  std::map<std::string, std::deque<std::pair<SimTime, std::size_t>>> yield_;
  std::optional<SimTime> first_look_;
  std::map<std::string, SimTime> last_guided_;
  std::map<std::string, SimTime> guide_pending_;  ///< blending: guidance routes sent and not yet done
  std::map<std::string, SimTime> last_attended_;
  std::map<std::string, Escape> escapes_;
  std::map<std::string, LookAround> looks_;
  std::map<std::string, int> failed_escapes_;       ///< escapes in a row that did not move the robot
  std::map<std::string, SimTime> given_up_until_;   ///< robots the operator leaves alone for a while
  std::map<std::string, SimTime> last_look_;
  std::map<std::string, std::deque<std::pair<SimTime, Vec2>>> progress_;
  std::set<std::uint32_t> labelled_;
  std::deque<SimTime> interactions_;
  /// Stuck alerts seen and not yet followed by the robot moving: where and when.
  struct StuckWatch {
    std::string robot;
    Vec2 at;
    SimTime seen;
  };
  std::map<std::uint64_t, StuckWatch> stuck_watch_;
  std::set<std::uint64_t> stuck_seen_;
  std::vector<double> free_s_;
  std::uint64_t sent_ = 0;
  OperatorActivity activity_;
  std::uint64_t decided_ = 0;  ///< commands decide() returned
  /// After each decision: the counters, commands decided, stuck alerts seen and robots freed so far.
  struct Counts {
    OperatorActivity activity;
    std::uint64_t decided = 0;
    std::size_t stuck_seen = 0, freed = 0;
  };
  AsOfHistory<Counts> counts_{Counts{}};
  OperatorLoad load_;
  SimTime last_look_at_;
};

}  // namespace usar::trials
