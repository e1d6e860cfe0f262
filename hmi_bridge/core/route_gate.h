#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "hmi_bridge/core/commands.h"

namespace usar::bridge {

/// Where a forwarded command goes: a robot controller's command topic, or the intervention service.
enum class Route { kJoystick, kWaypoints, kBehaviour, kMode, kEstop, kIntervention };

/// A DDS participant as the core sees it: its GUID prefix (the first 12 bytes of any of its
/// endpoints' GUIDs, so a reader's and a writer's of one participant compare equal).
using ParticipantKey = std::array<std::uint8_t, 12>;

/// Whether the bridge's path to a robot's controller is up, per controller-command topic, and the
/// forwards held until it is (docs/operator-api.md, "After a controller starts"). A route to robot
/// R on topic T is up once the bridge's writer on T has matched a reader of the participant that
/// published R's newest status; a sample written before that would be lost (the controller's
/// reader has not matched yet: a controller that just started or restarted). A new participant
/// publishing R's status (a restarted controller) takes the route down until its reader matches.
/// The intervention route is never held (no status names its participant). It also says whether
/// the recipient of a sent forward is still alive (reaches(): the lockstep waits for a live one's
/// verdict), and whether a held one's controller is starting (held_for_running(): waited for too).
/// Plain data, no clock: the deadline of a held forward is its ReplyTracker entry's. Not thread-safe.
class RouteGate {
 public:
  /// Why a route is not up.
  enum class State { kUp, kNoStatus, kNoMatchedReader };

  /// `robot`'s status came from participant `p` (every status sample; cheap when unchanged).
  /// Returns the forwards this released, in the order they were held.
  std::vector<std::pair<Route, OperatorCommand>> status_from(const std::string& robot, const ParticipantKey& p);
  /// The bridge's writer on `route` matched (`matched` true) or lost a reader of participant `p`.
  /// Returns the forwards this released, in the order they were held.
  std::vector<std::pair<Route, OperatorCommand>> reader_changed(Route route, const ParticipantKey& p, bool matched);

  /// Whether a forward on `route` to `robot` goes now.
  State state(Route route, const std::string& robot) const;
  /// Holds the forward `c` on `route` until that route is up; it is identified by its header's
  /// (operator, command id) (a group member's own id).
  void hold(Route route, const OperatorCommand& c);
  /// Removes the held forward (operator, command id) (its time ran out): the reason its route is
  /// still down, without the robot's name ("controller is not reachable yet (no matched reader)"),
  /// or nullopt if it is not held (it was sent).
  std::optional<std::string> drop(const std::pair<std::string, std::string>& key);
  std::size_t held() const { return held_.size(); }

  /// The text of a State other than kUp, without the robot's name.
  static std::string reason(State s);

  /// Who a forward on `route` to `robot` written now goes to: the participant that published the
  /// robot's newest status (its reader matched on `route`), or for the intervention route every
  /// participant with a reader matched on it; none declared not running. Empty if nobody.
  struct Recipient {
    Route route = Route::kJoystick;
    std::string robot;
    std::vector<ParticipantKey> participants;
  };
  Recipient recipient(Route route, const std::string& robot) const;
  /// Whether a forward written to `r` may still be answered: for a robot, its participant still
  /// publishes the robot's newest status, still has a reader matched on the route and was not
  /// declared not running; for the intervention route, one of its participants still has.
  ///
  /// The same idea as the lockstep's lockstep::PeerLiveness (common/lockstep/peer_wait.h: a peer
  /// is alive while the endpoint it last used is matched and no supervisor said its process is
  /// not running), kept apart because the facts differ: PeerLiveness follows the *writer* of a
  /// peer's last answer (the sim reads from its peers) and takes a writer that discovery unmatched
  /// as gone for good; here the bridge writes to its peers, so it follows the *participant* that
  /// published the robot's status and the bridge's writer's *readers* of it per route (counted: a
  /// participant may have several), a route whose reader unmatched is up again when one matches
  /// (and releases what it holds), and the intervention route has several recipients and no
  /// status. Only a supervisor's word (down_) is for good in both.
  bool reaches(const Recipient& r) const;
  /// A supervisor (the launcher, rt/usar/launch/services) says the process of `robot`'s
  /// controller is not running (exited, restarting, down): the participant that published its
  /// status is gone for good (discovery drops a killed process's readers only after the lease),
  /// and a late status sample of it is ignored; a restarted controller publishes from a new one.
  void controller_down(const std::string& robot);
  /// A supervisor says the process of `robot`'s controller runs (started, or started again): its
  /// readers will match. Until it says otherwise (controller_down()), a forward held for `robot`
  /// is waited for like a sent one (held_for_running()).
  void controller_running(const std::string& robot);
  /// Whether the held forward (operator, command id) is for a robot whose controller a supervisor
  /// last said runs (a controller starting: its reader has not matched yet). False if it is not
  /// held (sent, or dropped), or if no supervisor said so (nobody vouches for that controller).
  bool held_for_running(const std::pair<std::string, std::string>& key) const;
  /// A supervisor says the intervention service's process is not running: every participant
  /// with a reader matched on the intervention route now is gone for good.
  void intervention_down();

 private:
  struct Held {
    Route route;
    OperatorCommand command;
  };
  std::vector<std::pair<Route, OperatorCommand>> release();

  std::map<std::string, ParticipantKey> status_participant_;           ///< robot -> publisher of its status
  std::map<std::pair<Route, ParticipantKey>, int> matched_;            ///< readers matched per route and participant
  std::map<std::uint64_t, Held> held_;                                 ///< by arrival number (release order)
  std::map<std::pair<std::string, std::string>, std::uint64_t> held_by_key_;
  std::set<ParticipantKey> down_;  ///< declared not running by a supervisor: never alive again
  std::set<std::string> running_;  ///< robots whose controller a supervisor last said runs
  std::uint64_t next_ = 0;
};

}  // namespace usar::bridge
