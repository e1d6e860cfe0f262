#include "tests/support/process.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bench/support/run.h"
#include "bench/support/service.h"

namespace usar::testing {

std::string source_dir() {
  const char* s = std::getenv("USAR_SOURCE_DIR");
  return s ? s : ".";
}

std::string build_dir() {
  const char* s = std::getenv("USAR_BUILD_DIR");
  return s ? s : ".";
}

int test_domain() { return bench::domain_from_env(100); }

int test_ws_port() { return 20000 + 2 * test_domain(); }
int test_http_port() { return test_ws_port() + 1; }

std::vector<std::string> port_overrides() {
  return {"--set", "hmi.foxglove.port=" + std::to_string(test_ws_port()), "--set",
          "hmi.http.port=" + std::to_string(test_http_port())};
}

std::string bin(const std::string& name) { return build_dir() + "/bin/" + name; }

namespace {

std::string log_path_for(const std::string& name) {
  const std::string dir = build_dir() + "/tests/logs";
  std::filesystem::create_directories(dir);
  return dir + "/" + name + "." + std::to_string(getpid()) + ".log";
}

}  // namespace

// One per test case, so what the services keep under run/ (journals, the mission) is shared by
// the processes of one case (a restart continues it) and never by two cases or two test
// programs running at once.
std::string state_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("no_test");
  const std::string dir = build_dir() + "/tests/state/" + std::to_string(getpid()) + "_" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

namespace {

// A bench's services and a test's start alike (bench::service_options): the program from
// <build>/bin unless it is a path, its stop signals blocked where it unblocks them.
process::ChildOptions options_for(const std::string& program, const std::vector<std::string>& args,
                                  const std::vector<std::string>& extra_env, const std::string& log) {
  const bench::Service s{program, args, state_dir(), log, std::chrono::seconds(3), extra_env};
  return bench::service_options(s, build_dir() + "/bin");
}

int code_of(const std::optional<process::ExitStatus>& s) { return s ? s->shell_code() : -1; }

}  // namespace

Process::Process(std::string name, const std::string& program, const std::vector<std::string>& args,
                 const std::vector<std::string>& extra_env)
    : name_(std::move(name)), log_(log_path_for(name_)), child_(options_for(program, args, extra_env, log_)) {}

Process::~Process() = default;

bool Process::alive() { return child_.running(); }

void Process::signal(int sig) { child_.signal(sig); }

int Process::wait(std::chrono::milliseconds timeout) { return code_of(child_.wait(timeout)); }

int Process::stop(std::chrono::milliseconds grace) { return child_.stop(grace).status.shell_code(); }

std::string Process::output() const {
  std::ifstream f(log_);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

}  // namespace usar::testing
