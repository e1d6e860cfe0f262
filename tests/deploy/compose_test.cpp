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
const std::string kSecureCompose = testing::source_dir() + "/docker/docker-compose.secure.yml";

std::string compose_config(const std::string& file) {
  const std::string cmd = "docker-compose -f '" + file + "' config -q 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return "popen failed";
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe)) out += buf;
  return pclose(pipe) == 0 ? std::string() : "docker-compose config failed (apt-get install docker-compose):\n" + out;
}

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

TEST(Compose, DockerComposeAcceptsTheFile) { EXPECT_EQ(compose_config(kCompose), ""); }

// The secure profile's file (docs/security.md): each service has its own identity and mounts,
// read-only, the CA's certificate and CRL, the signed documents and its own identity's folder:
// no other service's key and never the CA's key.
TEST(SecureCompose, CommittedFileIsWhatTheLauncherGenerates) {
  unsetenv("USAR_DOMAIN");
  const Profile p = load_profile("secure");
  EXPECT_EQ(read(kSecureCompose), launch::compose_file(p, "secure"))
      << "docker/docker-compose.secure.yml is stale: regenerate it with\n"
         "  ./build/bin/usar_launch secure --compose > docker/docker-compose.secure.yml";
}

TEST(SecureCompose, EachServiceMountsOnlyItsOwnIdentityReadOnly) {
  unsetenv("USAR_DOMAIN");
  const Profile p = load_profile("secure");
  const YAML::Node doc = YAML::LoadFile(kSecureCompose);
  const auto plan = launch::plan_processes(p, "${USAR_PROFILE:-secure}", {});
  ASSERT_EQ(plan.size(), 6u) << "sim, three controllers, intervention, bridge";
  for (const auto& proc : plan) {
    std::string name = proc.name;
    for (auto& c : name)
      if (c == '_') c = '-';
    const YAML::Node svc = doc["services"][name];
    ASSERT_TRUE(svc) << "no compose service for " << proc.name;
    const auto cmd = svc["command"].as<std::vector<std::string>>();
    std::string identity;
    for (const auto& a : cmd)
      if (a.rfind("dds.security.identity=", 0) == 0) identity = a.substr(22);
    ASSERT_FALSE(identity.empty()) << name << " has no identity";
    EXPECT_NE(std::find(cmd.begin(), cmd.end(), "dds.security.dir=/etc/usar/security"), cmd.end()) << name;
    const auto volumes = svc["volumes"].as<std::vector<std::string>>();
    int identities = 0;
    for (const auto& v : volumes) {
      if (v.find("/etc/usar/security") == std::string::npos) continue;
      EXPECT_EQ(v.substr(v.size() - 3), ":ro") << name << ": " << v;
      EXPECT_EQ(v.find("ca.key"), std::string::npos) << name << " mounts the CA's key: " << v;
      if (v.find("/identities/") != std::string::npos) {
        ++identities;
        EXPECT_NE(v.find("/identities/" + identity + ":"), std::string::npos) << name << " mounts another identity: " << v;
      }
    }
    EXPECT_EQ(identities, 1) << name;
    for (const char* f : {"ca/ca.pem:", "ca/crl.pem:", "governance.p7s:", "permissions.p7s:"})
      EXPECT_TRUE(std::any_of(volumes.begin(), volumes.end(), [&](const std::string& v) { return v.find(f) != std::string::npos; }))
          << name << " lacks " << f;
  }
  EXPECT_EQ(doc["services"]["robot-3"]["command"].as<std::vector<std::string>>().back(), "robot_3");
  // Control: the default file mounts no security material at all.
  const YAML::Node plain = YAML::LoadFile(kCompose);
  for (const auto& svc : plain["services"]) {
    if (!svc.second["volumes"]) continue;
    for (const auto& v : svc.second["volumes"].as<std::vector<std::string>>())
      EXPECT_EQ(v.find("security"), std::string::npos) << svc.first.as<std::string>() << ": " << v;
  }
}

TEST(SecureCompose, DockerComposeAcceptsTheFile) { EXPECT_EQ(compose_config(kSecureCompose), ""); }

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
