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
#include <thread>

#include "tests/support/process.h"

namespace usar {
namespace {

using namespace std::chrono_literals;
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

TEST(OperatorTruth, TheSimulatedOperatorReadsOnlyWhatTheConsoleShows) {
  const char* env = std::getenv("USAR_DOMAIN");
  ASSERT_NE(env, nullptr) << "run through ctest (needs USAR_DOMAIN)";
  const int domain = std::atoi(env);
  Discovery listener;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* observer =
      factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT, &listener, fdds::StatusMask::none());
  ASSERT_NE(observer, nullptr);

  const std::string op_file = std::string(USAR_TRIALS_CONFIG_DIR) + "/operator.yaml";
  testing::Process op("operator_truth_op", "usar_operator", {"--operator", op_file, "--profile", "default"});
  // Its 9 readers and 8 writers are created at start-up; give discovery time to report them all.
  for (int i = 0; i < 100; ++i) {
    {
      std::lock_guard<std::mutex> lock(listener.mutex);
      if (listener.readers.size() >= 9 && listener.writers.size() >= 8) break;
    }
    std::this_thread::sleep_for(100ms);
  }
  std::this_thread::sleep_for(1s);
  std::set<std::string> readers, writers;
  {
    std::lock_guard<std::mutex> lock(listener.mutex);
    readers = listener.readers;
    writers = listener.writers;
  }
  factory->delete_participant(observer);
  EXPECT_TRUE(op.alive()) << op.output();

  // What the console shows: the clock, the world's public description, robot
  // status, camera frames (the vision panel), and the bridge's fleet state,
  // merged map, victim registry, alerts, and replies to its commands.
  const std::set<std::string> console{"rt/usar/clock",          "rt/usar/world",   "rt/usar/status",
                                      "rt/usar/sensors",        "rt/usar/fleet",   "rt/usar/merged_map",
                                      "rt/usar/victim_registry", "rt/usar/alerts", "rt/usar/operator/replies"};
  EXPECT_EQ(readers, console) << op.output();
  for (const auto& t : readers) {
    EXPECT_EQ(t.rfind("rt/usar/truth", 0), std::string::npos) << "the operator reads ground truth: " << t;
    EXPECT_NE(t, "rt/usar/sim_robot_state") << "the operator reads the simulator's robot state";
  }
  // And it acts only through the operator API.
  ASSERT_FALSE(writers.empty());
  for (const auto& t : writers)
    EXPECT_EQ(t.rfind("rt/usar/operator/", 0), 0u) << "the operator writes outside the operator API: " << t;
  op.stop();
}

}  // namespace
}  // namespace usar
