// Secure trials (docs/trials.md, "Secure trials"): which identity each process of a trial joins
// as, the trials kit's controller grants (exactly each world's robots), and when a secure trial
// fails instead of writing rows.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "trials/core/trial_security.h"
#include "trials/core/trial_system.h"

namespace {

using namespace usar::trials;
using Ids = std::vector<std::string>;

TEST(ControllerGrants, OneIdentityPerDistinctRobotListNamedByItsSize) {
  const auto g = controller_grants({{"robot_1", "robot_2", "robot_3"},
                                    {"robot_1", "robot_2", "robot_3"},
                                    {"robot_1", "robot_2", "robot_3", "robot_4", "robot_5", "robot_6"},
                                    {"a", "b", "c"},
                                    {}});
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].identity, "trials_controller_3");
  EXPECT_EQ(g[0].robots, (Ids{"robot_1", "robot_2", "robot_3"}));
  EXPECT_EQ(g[1].identity, "trials_controller_6");
  EXPECT_EQ(g[2].identity, "trials_controller_3_2");
  EXPECT_EQ(g[2].robots, (Ids{"a", "b", "c"}));
}

TEST(ControllerGrants, ATrialGetsTheGrantOfExactlyItsRobotsAndNoOther) {
  const auto g = controller_grants({{"robot_1", "robot_2", "robot_3"}, {"robot_1", "robot_2"}});
  EXPECT_EQ(trial_identities(g, {"robot_1", "robot_2"}).controller, "trials_controller_2");
  EXPECT_EQ(trial_identities(g, {"robot_1", "robot_2", "robot_3"}).controller, "trials_controller_3");
  // A superset is not enough: robot_1 alone must not get the three robots' grant.
  EXPECT_THROW(trial_identities(g, {"robot_1"}), std::runtime_error);
  try {
    trial_identities(g, {"robot_1", "robot_9"});
    FAIL() << "no grant names robot_1,robot_9";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("robot_1,robot_9"), std::string::npos) << e.what();
  }
}

TEST(ControllerGrants, TheRunnerReadsGroundTruthAsTrialsTheOperatorHasItsOwnIdentity) {
  const TrialIdentities ids = trial_identities(controller_grants({{"robot_1"}}), {"robot_1"});
  EXPECT_EQ(ids.runner, "trials");
  EXPECT_EQ(ids.recorder, "trials");
  EXPECT_EQ(ids.simulated_operator, "trials_operator");
  EXPECT_NE(ids.simulated_operator, ids.runner);
  EXPECT_EQ(ids.sim, "sim");
  EXPECT_EQ(ids.bridge, "bridge");
  EXPECT_EQ(ids.intervention, "intervention");
}

TEST(ControllerGrants, TheKitsArgumentsNameEachControllerAndItsRobots) {
  const auto g = controller_grants({{"robot_1", "robot_2"}, {"x"}});
  EXPECT_EQ(trials_kit_args("/s/security", g),
            (Ids{"trials-kit", "--dir", "/s/security", "--controller", "trials_controller_2=robot_1,robot_2",
                 "--controller", "trials_controller_1=x"}));
}

TEST(SecureTrialSystem, EachProcessJoinsWithItsOwnIdentity) {
  TrialSpec t;
  t.system = ControlSystem::kBlending;
  TrialFiles files{"/t/trial.yaml", "/op.yaml", "/t/stats.yaml"};
  files.identities = trial_identities(controller_grants({{"robot_1", "robot_2"}}), {"robot_1", "robot_2"});
  const auto procs = trial_system(t, {"robot_1", "robot_2"}, files);
  ASSERT_EQ(procs.size(), 5u);
  auto identity_of = [](const ProcessSpec& p) {
    for (std::size_t i = 0; i + 1 < p.args.size(); ++i)
      if (p.args[i] == "--set" && p.args[i + 1].rfind("dds.security.identity=", 0) == 0) return p.args[i + 1].substr(22);
    return std::string("(none)");
  };
  EXPECT_EQ(identity_of(procs[0]), "intervention");
  EXPECT_EQ(identity_of(procs[1]), "bridge");
  EXPECT_EQ(procs[2].program, "usar_operator");
  EXPECT_EQ(identity_of(procs[2]), "trials_operator");
  EXPECT_EQ(procs[3].program, "usar_controller");
  EXPECT_EQ(identity_of(procs[3]), "trials_controller_2");
  EXPECT_EQ(procs[3].args.back(), "robot_1,robot_2");
  EXPECT_EQ(identity_of(procs[4]), "sim");
  // The control: without identities no process names one (the plain trial's arguments).
  files.identities.reset();
  for (const auto& p : trial_system(t, {"robot_1", "robot_2"}, files)) EXPECT_EQ(identity_of(p), "(none)") << p.name;
}

TEST(SecureTrialVerdict, AStartThatNeverLeavesTickZeroFailsNamingWhomTheRunnerNeverAuthenticated) {
  EXPECT_FALSE(secure_start_failure(kSecureStartTimeoutS - 0.1, {"'usar_sim'"}));
  const auto why = secure_start_failure(kSecureStartTimeoutS, {"'usar_controller'"});
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("did not leave tick 0 within 30 s"), std::string::npos) << *why;
  EXPECT_NE(why->find("never authenticated 'usar_controller'"), std::string::npos) << *why;
  EXPECT_NE(why->find("docs/security.md"), std::string::npos) << *why;
  const auto none = secure_start_failure(kSecureStartTimeoutS + 5, {});
  ASSERT_TRUE(none);
  EXPECT_NE(none->find("authenticated every participant it discovered"), std::string::npos) << *none;
}

// Seen twice in 18 runs of security_trials_test at load 50: the sim started without a peer after
// its 20-s start bound, then waited at tick 6 for it until the trial's 120-s timeout.
TEST(SecureTrialVerdict, ASystemThatStopsTickingAfterItsStartFailsAsAPeerThatNeverConverged) {
  EXPECT_FALSE(secure_stall_failure(kSecureStartTimeoutS - 0.1, 6));
  const auto why = secure_stall_failure(kSecureStartTimeoutS, 6);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("stopped at tick 6: no tick for 30 s"), std::string::npos) << *why;
  EXPECT_NE(why->find("docs/security.md \"Open: secure participants that never converge\""), std::string::npos)
      << *why;
}

TEST(SecureTrialVerdict, ASoundTrialPassesAndEveryMissingPeerSymptomFailsIt) {
  EXPECT_FALSE(secure_trial_failure({}));
  SecureTrialHealth h;
  h.lockstep_timeouts = 2;
  ASSERT_TRUE(secure_trial_failure(h));
  EXPECT_NE(secure_trial_failure(h)->find("2 lockstep timeout(s)"), std::string::npos);
  EXPECT_NE(secure_trial_failure(h)->find("no rows written"), std::string::npos);
  for (int which = 0; which < 3; ++which) {
    SecureTrialHealth one;
    (which == 0 ? one.truth_ticks_incomplete : which == 1 ? one.incomplete_views : one.unanswered) = 1;
    EXPECT_TRUE(secure_trial_failure(one)) << which;
  }
  SecureTrialHealth late_inputs;
  late_inputs.intervention_incomplete_ticks = 1;
  ASSERT_TRUE(secure_trial_failure(late_inputs));
  EXPECT_NE(secure_trial_failure(late_inputs)->find("1 tick(s) the intervention service released"), std::string::npos);
  SecureTrialHealth unknown;
  unknown.intervention_incomplete_ticks.reset();
  EXPECT_TRUE(secure_trial_failure(unknown));
}

// The intervention service's last line (intervention/node/intervention_node.cpp), as it writes it.
TEST(SecureTrialVerdict, TheInterventionServicesIncompleteTicksAreReadFromItsLastLine) {
  EXPECT_EQ(intervention_incomplete_ticks("INFO  intervention: raised ...\n"
                                          "INFO  intervention: stopped (lockstep: 0 tick(s) released incomplete, 0 "
                                          "input(s) late)\n"),
            std::optional<std::uint64_t>(0));
  EXPECT_EQ(intervention_incomplete_ticks("WARN  intervention: lockstep: released tick 1: ... missing\n"
                                          "INFO  intervention: stopped (lockstep: 1 tick(s) released incomplete, 6 "
                                          "input(s) late)\n"),
            std::optional<std::uint64_t>(1));
  EXPECT_FALSE(intervention_incomplete_ticks("INFO  intervention: 6 recogniser(s) active\n"));
  EXPECT_FALSE(intervention_incomplete_ticks("INFO  intervention: stopped\n"));
}

}  // namespace
