#include "tests/support/process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace usar::testing {

std::string source_dir() {
  const char* s = std::getenv("USAR_SOURCE_DIR");
  return s ? s : ".";
}

std::string build_dir() {
  const char* s = std::getenv("USAR_BUILD_DIR");
  return s ? s : ".";
}

int test_domain() {
  const char* s = std::getenv("USAR_DOMAIN");
  return s ? std::atoi(s) : 150;
}

int test_ws_port() { return 20000 + 2 * test_domain(); }
int test_http_port() { return test_ws_port() + 1; }

std::vector<std::string> port_overrides() {
  return {"--set", "hmi.foxglove.port=" + std::to_string(test_ws_port()), "--set",
          "hmi.http.port=" + std::to_string(test_http_port())};
}

std::string bin(const std::string& name) { return build_dir() + "/bin/" + name; }

Process::Process(std::string name, const std::string& program, const std::vector<std::string>& args,
                 const std::vector<std::string>& extra_env)
    : name_(std::move(name)) {
  const std::string dir = build_dir() + "/tests/logs";
  std::filesystem::create_directories(dir);
  log_ = dir + "/" + name_ + "." + std::to_string(getpid()) + ".log";
  const std::string path = program.find('/') == std::string::npos ? bin(program) : program;
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    setpgid(0, 0);
    for (const auto& e : extra_env) putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(path.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(path.c_str(), argv.data());
    _exit(127);
  }
}

Process::~Process() {
  if (!reaped_) stop(std::chrono::seconds(3));
}

bool Process::alive() {
  if (reaped_) return false;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) == pid_) {
    reaped_ = true;
    status_ = st;
    return false;
  }
  return true;
}

void Process::signal(int sig) {
  if (!reaped_) kill(pid_, sig);
}

namespace {
int decode(int st) {
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return 128 + WTERMSIG(st);
  return -1;
}
}  // namespace

int Process::wait(std::chrono::milliseconds timeout) {
  if (reaped_) return decode(status_);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!alive()) return decode(status_);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

int Process::stop(std::chrono::milliseconds grace) {
  if (reaped_) return decode(status_);
  kill(pid_, SIGCONT);
  kill(pid_, SIGTERM);
  int rc = wait(grace);
  if (rc == -1) {
    kill(-pid_, SIGKILL);
    kill(pid_, SIGKILL);
    rc = wait(std::chrono::seconds(5));
  }
  return rc;
}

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
