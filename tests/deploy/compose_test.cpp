// The deployment files agree with the launcher: docker/docker-compose.yml is
// exactly what `usar_launch --compose default` generates from the same process
// plan, docker-compose accepts it (without an engine), and the Dockerfile
// installs from the project's one package list.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "system/profile/profile.h"
#include "launcher/compose.h"
#include "launcher/process_plan.h"
#include "tests/support/process.h"

namespace usar {
namespace {

std::string read(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

const std::string kCompose = testing::source_dir() + "/docker/docker-compose.yml";

TEST(Compose, CommittedFileIsWhatTheLauncherGenerates) {
  unsetenv("USAR_DOMAIN");
  const Profile p = load_profile("default");
  EXPECT_EQ(read(kCompose), launch::compose_file(p, "default"))
      << "docker/docker-compose.yml is stale: regenerate it with\n"
         "  ./build/bin/usar_launch default --compose > docker/docker-compose.yml";
}

TEST(Compose, EveryProcessOfTheProfileIsAServiceWithTheSameCommand) {
  unsetenv("USAR_DOMAIN");
  const Profile p = load_profile("default");
  const YAML::Node doc = YAML::LoadFile(kCompose);
  const auto plan = launch::plan_processes(p, "${USAR_PROFILE:-default}", {});
  ASSERT_EQ(plan.size(), 6u) << "sim, three controllers, intervention, bridge";
  for (const auto& proc : plan) {
    std::string name = proc.name;
    for (auto& c : name)
      if (c == '_') c = '-';
    const YAML::Node svc = doc["services"][name];
    ASSERT_TRUE(svc) << "no compose service for " << proc.name;
    const auto cmd = svc["command"].as<std::vector<std::string>>();
    ASSERT_FALSE(cmd.empty());
    EXPECT_EQ(cmd[0], proc.program) << name;
    // The profile's own arguments appear in order (the compose file adds container settings).
    std::size_t at = 1;
    for (const auto& a : proc.args) {
      while (at < cmd.size() && cmd[at] != a) ++at;
      EXPECT_LT(at, cmd.size()) << name << " lacks argument " << a;
    }
    EXPECT_TRUE(svc["healthcheck"]) << name;
  }
  const YAML::Node bridge = doc["services"]["hmi"];
  ASSERT_TRUE(bridge);
  const auto ports = bridge["ports"].as<std::vector<std::string>>();
  EXPECT_EQ(ports.size(), 2u) << "console and Foxglove ports published";
  EXPECT_TRUE(doc["services"]["discovery-server"]) << "optional Discovery Server";
  EXPECT_TRUE(doc["volumes"]["usar-state"]) << "alert journal volume";
}

TEST(Compose, RestartPoliciesFollowTheLaunchersRestartSemantics) {
  unsetenv("USAR_DOMAIN");
  const Profile p = load_profile("default");
  const YAML::Node doc = YAML::LoadFile(kCompose);
  const std::string budget = "on-failure:" + std::to_string(p.launch.restart.max_restarts);
  EXPECT_EQ(doc["services"]["sim"]["restart"].as<std::string>(), "no") << "a new sim would teleport the robots";
  for (const char* name : {"robot-1", "robot-2", "robot-3", "intervention", "hmi"})
    EXPECT_EQ(doc["services"][name]["restart"].as<std::string>(), budget) << name;
  // The controllers keep the operator's settings where a restarted container finds them.
  for (const char* name : {"robot-1", "robot-2", "robot-3"}) {
    const auto cmd = doc["services"][name]["command"].as<std::vector<std::string>>();
    EXPECT_NE(std::find(cmd.begin(), cmd.end(), "controller.state_dir=/var/lib/usar/controllers"), cmd.end()) << name;
    const auto volumes = doc["services"][name]["volumes"].as<std::vector<std::string>>();
    EXPECT_EQ(volumes, std::vector<std::string>{"usar-state:/var/lib/usar"}) << name;
  }
  // The policy follows the profile; control cases: none allowed, and restarts off.
  launch::RestartConfig r;
  r.max_restarts = 2;
  EXPECT_EQ(launch::compose_restart("usar_controller", r), "on-failure:2");
  EXPECT_EQ(launch::compose_restart("usar_bridge", r), "on-failure:2");
  EXPECT_EQ(launch::compose_restart("usar_sim", r), "\"no\"");
  r.max_restarts = 0;
  EXPECT_EQ(launch::compose_restart("usar_controller", r), "\"no\"");
  r.max_restarts = 2;
  r.enabled = false;
  EXPECT_EQ(launch::compose_restart("usar_intervention", r), "\"no\"");
}

// The bridge's ports are published beyond the container's loopback, where the
// bridge refuses to run without operators' tokens (docs/security.md): the
// compose file names the token file and mounts it read-only.
TEST(Compose, TheBridgeAuthenticatesOperatorsWithAMountedTokenFile) {
  const YAML::Node doc = YAML::LoadFile(kCompose);
  const YAML::Node bridge = doc["services"]["hmi"];
  ASSERT_TRUE(bridge);
  const auto cmd = bridge["command"].as<std::vector<std::string>>();
  EXPECT_NE(std::find(cmd.begin(), cmd.end(), "hmi.foxglove.host=0.0.0.0"), cmd.end());
  EXPECT_NE(std::find(cmd.begin(), cmd.end(), "hmi.auth.tokens_file=/etc/usar/operator-tokens.yaml"), cmd.end());
  const auto volumes = bridge["volumes"].as<std::vector<std::string>>();
  EXPECT_NE(std::find(volumes.begin(), volumes.end(),
                      "${USAR_TOKENS_FILE:-./operator-tokens.yaml}:/etc/usar/operator-tokens.yaml:ro"),
            volumes.end());
}

TEST(Compose, TheEntryPointRestoresAControllersStateOnlyWhenDockerRestartsIt) {
  const std::string entry = read(testing::source_dir() + "/docker/usar-entrypoint");
  EXPECT_NE(entry.find("controller.restore_state=true"), std::string::npos);
  EXPECT_NE(entry.find("/tmp/usar-controller-started"), std::string::npos)
      << "the first start of a container must not restore an earlier mission's state";
}

TEST(Compose, DockerComposeAcceptsTheFile) {
  const std::string cmd = "docker-compose -f '" + kCompose + "' config -q 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe)) out += buf;
  const int rc = pclose(pipe);
  EXPECT_EQ(rc, 0) << "docker-compose config failed (apt-get install docker-compose):\n" << out;
}

TEST(Compose, TheImageInstallsFromTheOnePackageList) {
  const std::string dockerfile = read(testing::source_dir() + "/docker/Dockerfile");
  EXPECT_NE(dockerfile.find("./usar packages build,node"), std::string::npos);
  EXPECT_NE(dockerfile.find("usar packages runtime"), std::string::npos);
  EXPECT_NE(dockerfile.find("USER usar"), std::string::npos) << "runs as a non-root user";
  EXPECT_NE(dockerfile.find("FROM debian:bookworm AS build"), std::string::npos);
}

// Packages of one role in deps/debian-packages.txt (the format `./usar packages` reads).
std::vector<std::string> packages_of(const std::string& role) {
  std::istringstream list(read(testing::source_dir() + "/deps/debian-packages.txt"));
  std::vector<std::string> out;
  std::string line;
  while (std::getline(list, line)) {
    std::istringstream fields(line);
    std::string name, roles;
    if (!(fields >> name >> roles) || name[0] == '#') continue;
    std::istringstream each(roles);
    for (std::string r; std::getline(each, r, ',');)
      if (r == role) out.push_back(name);
  }
  return out;
}

// The runtime stage ships no compiler and no Node (docs/deployment.md): its role names none,
// and the stage copies built files only. Control: the build and node roles do name them.
TEST(Compose, TheRuntimeImageHoldsNoCompilerAndNoNode) {
  const std::vector<std::string> toolchain = {"build-essential", "g++", "gcc", "clang-14", "cmake",
                                              "ccache", "fastddsgen", "nodejs", "npm"};
  const auto has = [](const std::vector<std::string>& v, const std::string& p) {
    return std::find(v.begin(), v.end(), p) != v.end();
  };
  const auto runtime = packages_of("runtime");
  ASSERT_FALSE(runtime.empty());
  for (const auto& p : toolchain) EXPECT_FALSE(has(runtime, p)) << p << " in the runtime role";
  EXPECT_TRUE(has(packages_of("build"), "build-essential"));
  EXPECT_TRUE(has(packages_of("node"), "nodejs"));
  const std::string dockerfile = read(testing::source_dir() + "/docker/Dockerfile");
  const std::string runtime_stage = dockerfile.substr(dockerfile.find("AS runtime"));
  EXPECT_EQ(runtime_stage.find("packages build"), std::string::npos) << "the runtime stage installs build packages";
  EXPECT_NE(runtime_stage.find("COPY --from=binaries /opt/usar /opt/usar"), std::string::npos);
}

}  // namespace
}  // namespace usar
