// The cost of the `secure` profile (docs/security.md, "Cost"), measured in one run against the
// plain profile: the sensor -> command loop latency (a frame of tick k seen by an observer ->
// the controller's command for tick k seen by the same observer), the bridge's added latency
// (an operator joystick command written -> its validated copy on rt/usar/robot/joystick) and
// the CPU of the sim and the controller, for: plain, secure with sensor frames signed (the
// shipped governance) and secure with sensor frames encrypted.
//
//   security_cost_bench [SECONDS]   (default 20 per configuration; prints a Markdown table)
//
// Runs the real services on USAR_DOMAIN (default 27) with material made by usar-security in a
// temporary directory. A measuring program, not a test: nothing is asserted.
#include <unistd.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "bench/support/proc.h"
#include "bench/support/stats.h"
#include "common/dds/endpoint.h"
#include "system/profile/profile.h"
#include "tests/support/process.h"

namespace {

namespace fs = std::filesystem;
namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;
using usar::Profile;
using usar::testing::Process;

double now_ms() {
  return std::chrono::duration<double, std::milli>(Clock::now().time_since_epoch()).count();
}

using usar::bench::cpu_seconds;
using usar::bench::percentile;

struct Result {
  std::string name;
  std::vector<double> loop_ms, bridge_ms;
  double sim_cpu = 0, controller_cpu = 0, bridge_cpu = 0;
};

Result measure(const std::string& name, const std::string& dir, double seconds) {
  Result r;
  r.name = name;
  std::vector<std::string> overrides;
  if (!dir.empty()) overrides = {"dds.security.dir=" + dir, "dds.security.identity=tests"};
  const Profile p = usar::load_profile(dir.empty() ? "default" : "secure", overrides);
  auto args = [&](const std::string& identity) {
    std::vector<std::string> a{"--profile", dir.empty() ? "default" : "secure"};
    for (const auto& o : usar::testing::port_overrides()) a.push_back(o);
    if (!dir.empty()) {
      a.insert(a.end(), {"--set", "dds.security.dir=" + dir, "--set", "dds.security.identity=" + identity});
    }
    return a;
  };
  usar::dds::Participant obs(p.dds, p.qos, p.time_scale(), "secdds_bench_observer");
  std::mutex m;
  std::map<std::pair<std::string, std::uint64_t>, double> frame_at;
  std::map<std::string, double> sent_at;
  bool measuring = false;
  usar::dds::Reader<msg::SensorFrame_PubSubType>::Options fo;
  fo.on_sample = [&](const msg::SensorFrame_& f, const auto&) {
    std::lock_guard<std::mutex> l(m);
    frame_at.emplace(std::make_pair(f.robot_id(), f.tick()), now_ms());
  };
  usar::dds::Reader<msg::SensorFrame_PubSubType> frames(obs, usar::dds::topic::kSensors, fo);
  usar::dds::Reader<msg::VelocityCommand_PubSubType>::Options co;
  co.on_sample = [&](const msg::VelocityCommand_& c, const auto&) {
    const double t = now_ms();
    std::lock_guard<std::mutex> l(m);
    auto it = frame_at.find({c.robot_id(), c.tick()});
    if (measuring && it != frame_at.end()) r.loop_ms.push_back(t - it->second);
  };
  usar::dds::Reader<msg::VelocityCommand_PubSubType> cmds(obs, usar::dds::topic::kCmdVel, co);
  usar::dds::Reader<msg::JoystickCommand_PubSubType>::Options jo;
  jo.on_sample = [&](const msg::JoystickCommand_& j, const auto&) {
    const double t = now_ms();
    std::lock_guard<std::mutex> l(m);
    auto it = sent_at.find(j.command_id());
    if (measuring && it != sent_at.end()) r.bridge_ms.push_back(t - it->second);
  };
  usar::dds::Reader<msg::JoystickCommand_PubSubType> forwarded(obs, usar::dds::topic::kRobotJoystick, jo);
  usar::dds::Writer<msg::JoystickCommand_PubSubType> joystick(obs, usar::dds::topic::kOpJoystick);

  Process sim("bench_sim_" + name, "usar_sim", args("sim"));
  auto ca = args("controller_1");
  ca.insert(ca.end(), {"--robots", "robot_1,robot_2,robot_3"});
  Process controller("bench_ctl_" + name, "usar_controller", ca);
  Process bridge("bench_bridge_" + name, "usar_bridge", args("bridge"));
  // Warm up until commands flow (discovery and, when secure, authentication are done).
  const auto warm_end = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < warm_end) {
    {
      std::lock_guard<std::mutex> l(m);
      if (frame_at.size() > 100) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const double sim0 = cpu_seconds(sim.pid()), ctl0 = cpu_seconds(controller.pid()), br0 = cpu_seconds(bridge.pid());
  {
    std::lock_guard<std::mutex> l(m);
    measuring = true;
  }
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  int k = 0;
  while (Clock::now() < end) {
    msg::JoystickCommand_ j;
    j.command_id("bench-" + std::to_string(k++));
    j.operator_id("bench");
    j.robot_id("robot_1");
    j.forward(0.0);
    j.left(0.0);
    j.released(true);
    {
      std::lock_guard<std::mutex> l(m);
      sent_at[j.command_id()] = now_ms();
    }
    joystick.write(j);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  {
    std::lock_guard<std::mutex> l(m);
    measuring = false;
  }
  r.sim_cpu = 100.0 * (cpu_seconds(sim.pid()) - sim0) / seconds;
  r.controller_cpu = 100.0 * (cpu_seconds(controller.pid()) - ctl0) / seconds;
  r.bridge_cpu = 100.0 * (cpu_seconds(bridge.pid()) - br0) / seconds;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 20.0;
  if (std::getenv("USAR_DOMAIN") == nullptr) setenv("USAR_DOMAIN", "27", 1);
  setenv("USAR_SOURCE_DIR", USAR_BENCH_SOURCE_DIR, 0);
  setenv("USAR_BUILD_DIR", USAR_BENCH_BUILD_DIR, 0);
  const fs::path base = fs::temp_directory_path() / ("usar_secbench_" + std::to_string(::getpid()));
  const std::string script = usar::testing::source_dir() + "/system/security/usar-security";
  for (const char* kind : {"SIGN", "ENCRYPT"}) {
    const std::string cmd = script + " init --tests --controllers 1 --robots-per-controller 3 --sensors " + kind + " --dir " +
                            (base / kind).string() + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "failed: %s\n", cmd.c_str());
      return 1;
    }
  }
  std::vector<Result> results;
  results.push_back(measure("plain", "", seconds));
  results.push_back(measure("secure_sensors_sign", (base / "SIGN").string(), seconds));
  results.push_back(measure("secure_sensors_encrypt", (base / "ENCRYPT").string(), seconds));
  fs::remove_all(base);
  std::printf("| configuration | loop p50 ms | loop p99 ms | loop samples | bridge p50 ms | bridge p99 ms | bridge samples "
              "| sim CPU %% | controller CPU %% | bridge CPU %% |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : results)
    std::printf("| %s | %.2f | %.2f | %zu | %.2f | %.2f | %zu | %.1f | %.1f | %.1f |\n", r.name.c_str(),
                percentile(r.loop_ms, 0.5), percentile(r.loop_ms, 0.99), r.loop_ms.size(), percentile(r.bridge_ms, 0.5),
                percentile(r.bridge_ms, 0.99), r.bridge_ms.size(), r.sim_cpu, r.controller_cpu, r.bridge_cpu);
  return 0;
}
