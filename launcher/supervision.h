#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "launcher/core/restart_policy.h"
#include "launcher/process_plan.h"
#include "launcher/supervisor.h"

namespace usar::launch {

/// Carries out the restart policy (launcher/core/restart_policy.h) on a Supervisor's processes:
/// a death is restarted after its backoff, or left down, or ends the run; every change of a
/// service's state is printed and handed to `on_change` (the status monitor, the service-state topic).
class Supervision {
 public:
  enum class Outcome {
    kContinue,  ///< keep running
    kFinished,  ///< the sim finished its run (a clean exit): stop everything, exit 0
    kFailed,    ///< a death the run cannot survive (the sim; the bridge past its budget): stop everything, exit 3
  };

  Supervision(Supervisor& supervisor, const std::vector<ProcessSpec>& plan, RestartConfig config,
              std::function<void(const ServiceState&)> on_change);

  /// Handles the exits of one Supervisor::poll at `now_s` (seconds, steady clock) and starts the
  /// restarts that are due. Throws std::runtime_error if a restart cannot be started.
  Outcome step(const std::vector<Supervisor::Exit>& exits, double now_s);

  /// Every service's state, in start order.
  const std::vector<ServiceState>& states() const { return states_; }

 private:
  ServiceState& state(const std::string& name);
  void changed(const ServiceState& s);

  Supervisor& supervisor_;
  RestartPolicy policy_;
  std::function<void(const ServiceState&)> on_change_;
  std::vector<ServiceState> states_;
  std::map<std::string, double> due_;  ///< pending restarts: service -> when (now_s)
  std::map<std::string, std::string> reports_;  ///< service -> its handshake report (ProcessSpec::handshake_report)
  std::map<std::string, std::vector<std::string>> ignored_;  ///< service -> peers past its handshake bound
  std::set<std::string> watch_off_;  ///< services past the bound of an unreported stall: started without the watch
};

}  // namespace usar::launch
