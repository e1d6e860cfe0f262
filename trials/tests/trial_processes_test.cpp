// A trial stopped at once after its start (an interrupted study, a trial that fails at start-up)
// ends its services cleanly: TrialProcesses starts each with SIGTERM and SIGINT blocked until it
// has installed its handlers (node::install_signal_handlers()), as the launcher does. The
// services are stand-ins: the launcher's probe of a service's start-up (launcher/tests/signal_probe.cpp).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/temp_dir.h"
#include "trials/node/trial_processes.h"

namespace usar::trials {
namespace {

const std::string kProbeDir = USAR_PROBE_DIR;

ProcessSpec probe(const std::string& name, int startup_ms) {
  return {name, "launcher_signal_probe", {"--startup-ms", std::to_string(startup_ms)}};
}

TEST(TrialProcesses, ATrialStoppedAtOnceAfterItsStartEndsEveryServiceCleanly) {
  testing::TempDir dir("usar_trial_processes");
  // The sim comes last and is stopped first; the intervention service takes a while to start
  // (150 ms, as a profile load does): the stop reaches it before its handlers exist.
  const std::vector<ProcessSpec> system{probe("intervention", 150), probe("controller", 0), probe("sim", 0)};
  for (int i = 0; i < 10; ++i) {
    TrialProcesses trial(system, kProbeDir, dir.path());
    const std::vector<std::string> unclean = trial.stop();  // SIGTERM at once after the start
    ASSERT_TRUE(unclean.empty()) << "run " << i << ": " << unclean.front();
  }
}

}  // namespace
}  // namespace usar::trials
