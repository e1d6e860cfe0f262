// The key filter under DDS Security (issue 20, docs/topics.md "Key filter"): the packed filter
// parameters travel in encrypted discovery (the governance's discovery protection), and the
// writer filters encrypted sensor frames (rt/usar/sensors: data ENCRYPT) for a remote reader.
// The same check as common/tests/key_filter_fleet_test.cpp, with both participants authenticated
// by the secure profile's material; an unfiltered reader beside the filtered one is the control.
#include <gtest/gtest.h>
#include <usar_idl/sensorsPubSubTypes.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include "common/dds/topics.h"
#include "common/tests/key_filter_fleet.h"
#include "system/profile/profile.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace msg = usar_msgs::msg::dds_;

namespace fs = std::filesystem;

// The secure profile's material, made once per run of this binary (openssl takes tens of seconds
// on a loaded machine) and removed at exit.
const fs::path& material() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("usar_seckeyfilter_" + std::to_string(::getpid()));
    fs::remove_all(d);
    const std::string cmd = testing::source_dir() + "/system/security/usar-security init --tests --controllers 1 --dir " +
                            d.string() + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("could not make the security material: " + cmd);
    return d;
  }();
  struct RemovedAtExit {
    ~RemovedAtExit() {
      std::error_code ec;  // never throws at exit; a leftover directory is harmless
      fs::remove_all(dir, ec);
    }
  };
  static RemovedAtExit removed;
  return dir;
}

void expect_secure_writer_filters_for(std::size_t n) {
  const Profile p = load_profile("secure", {"dds.security.dir=" + material().string(), "dds.security.identity=tests"});
  ASSERT_TRUE(p.dds.security.enabled());
  dds::fleet_test::DiscoveredFilters seen;  // outlives the participant that calls it
  dds::Participant pub(p.dds, p.qos, p.time_scale(), "seckeyfilter_pub");
  ASSERT_EQ(pub.native()->set_listener(&seen, fdds::StatusMask::none()), ReturnCode_t::RETCODE_OK);
  dds::Participant sub(p.dds, p.qos, p.time_scale(), "seckeyfilter_sub");
  dds::fleet_test::expect_writer_filters_for<msg::SensorFrame_PubSubType>(pub, seen, sub, dds::topic::kSensors, n,
                                                                    30000);  // the handshakes under load
}

TEST(SecureKeyFilter, AWriterFiltersEncryptedFramesForThreeRobots) { expect_secure_writer_filters_for(3); }
TEST(SecureKeyFilter, AWriterFiltersEncryptedFramesFor250Robots) { expect_secure_writer_filters_for(250); }
TEST(SecureKeyFilter, AWriterFiltersEncryptedFramesFor1000Robots) { expect_secure_writer_filters_for(1000); }

}  // namespace
}  // namespace usar
