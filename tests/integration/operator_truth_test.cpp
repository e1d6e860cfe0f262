// The simulated operator must see only what the operator console shows
// (issue 8): it never subscribes to ground truth. Checked over DDS discovery:
// every reader and writer the running usar_operator announces is listed and
// compared with what the console has.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <gtest/gtest.h>

#include <cstdlib>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "tests/support/observer.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace fdds = eprosima::fastdds::dds;

class Discovery : public fdds::DomainParticipantListener {
 public:
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERED_READER) return;
    std::lock_guard<std::mutex> lock(mutex);
    readers.insert(info.info.topicName().to_string());
  }
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    if (info.status != eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
    std::lock_guard<std::mutex> lock(mutex);
    writers.insert(info.info.topicName().to_string());
  }
  std::mutex mutex;
  std::set<std::string> readers, writers;
};

struct Endpoints {
  std::set<std::string> readers, writers;
  bool alive = false;
  std::string output;
};

/// The topics a usar_operator started with `extra` arguments reads and writes, over discovery.
Endpoints announced(const std::vector<std::string>& extra, std::size_t readers_expected, std::size_t writers_expected) {
  const int domain = testing::test_domain();  // the test's own (USAR_DOMAIN), as the operator's
  Discovery listener;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* observer =
      factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT, &listener, fdds::StatusMask::none());
  EXPECT_NE(observer, nullptr);
  const std::string op_file = std::string(USAR_TRIALS_CONFIG_DIR) + "/operator.yaml";
  std::vector<std::string> args{"--operator", op_file, "--profile", "default"};
  args.insert(args.end(), extra.begin(), extra.end());
  testing::Process op("operator_truth_op", "usar_operator", args);
  // Its readers and writers are created at start-up, before it says it is deciding (its start-up
  // line is the one report that it is set up; each endpoint was announced over discovery as it was
  // created, before that line was written), and discovery reported at least as many as expected.
  testing::wait_until([&] {
    if (op.output().find("simulated operator '") == std::string::npos) return false;
    std::lock_guard<std::mutex> lock(listener.mutex);
    return listener.readers.size() >= readers_expected && listener.writers.size() >= writers_expected;
  }, testing::kEventDeadline);
  Endpoints e;
  {
    std::lock_guard<std::mutex> lock(listener.mutex);
    e.readers = listener.readers;
    e.writers = listener.writers;
  }
  factory->delete_participant(observer);
  e.alive = op.alive();
  e.output = op.output();
  op.stop();
  return e;
}

void expect_no_truth(const Endpoints& e) {
  for (const auto& t : e.readers) {
    EXPECT_EQ(t.rfind("rt/usar/truth", 0), std::string::npos) << "the operator reads ground truth: " << t;
    EXPECT_NE(t, "rt/usar/sim_robot_state") << "the operator reads the simulator's robot state";
  }
}

TEST(OperatorTruth, TheSimulatedOperatorReadsOnlyWhatTheConsoleShows) {
  const Endpoints e = announced({}, 9, 8);
  EXPECT_TRUE(e.alive) << e.output;
  // What the console shows: the clock, the world's public description, robot
  // status, camera frames (the vision panel), and the bridge's fleet state,
  // merged map, victim registry, alerts, and replies to its commands.
  const std::set<std::string> console{"rt/usar/clock",          "rt/usar/world",   "rt/usar/status",
                                      "rt/usar/sensors",        "rt/usar/fleet",   "rt/usar/merged_map",
                                      "rt/usar/victim_registry", "rt/usar/alerts", "rt/usar/operator/replies"};
  EXPECT_EQ(e.readers, console) << e.output;
  expect_no_truth(e);
  // And it acts only through the operator API.
  ASSERT_FALSE(e.writers.empty());
  for (const auto& t : e.writers)
    EXPECT_EQ(t.rfind("rt/usar/operator/", 0), 0u) << "the operator writes outside the operator API: " << t;
}

// In lockstep it merges the robots' own map updates (the console gets them too, and the
// bridge's merged map is their merge), reads how far the registry and the alerts are decided,
// and reports each decision tick ready to the sim: still no ground truth, and still acting on
// the system only through the operator API.
TEST(OperatorTruth, InLockstepItAlsoReadsOnlyWhatTheConsoleShows) {
  const Endpoints e = announced({"--set", "sim.clock.mode=lockstep", "--set", "sim.clock.lockstep_operators=1"}, 11, 9);
  EXPECT_TRUE(e.alive) << e.output;
  const std::set<std::string> console{"rt/usar/clock",           "rt/usar/world",
                                      "rt/usar/status",          "rt/usar/sensors",
                                      "rt/usar/fleet",           "rt/usar/map_updates",
                                      "rt/usar/victim_registry", "rt/usar/victim_registry/progress",
                                      "rt/usar/alerts",          "rt/usar/alerts/progress",
                                      "rt/usar/operator/replies"};
  EXPECT_EQ(e.readers, console) << e.output;
  expect_no_truth(e);
  ASSERT_FALSE(e.writers.empty());
  for (const auto& t : e.writers) {
    if (t == "rt/usar/lockstep/ready") continue;  // lockstep bookkeeping, read by the sim only
    EXPECT_EQ(t.rfind("rt/usar/operator/", 0), 0u) << "the operator writes outside the operator API: " << t;
  }
  EXPECT_TRUE(e.writers.count("rt/usar/lockstep/ready")) << e.output;
}

}  // namespace
}  // namespace usar
