#include "launcher/supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace usar::launch {

Supervisor::Supervisor(std::string bin_dir, double stop_grace_s, bool colour)
    : bin_dir_(std::move(bin_dir)), grace_s_(stop_grace_s), colour_(colour) {}

Supervisor::~Supervisor() { stop_all(); }

void Supervisor::start(const ProcessSpec& spec) {
  const std::string path = bin_dir_ + "/" + spec.program;
  if (access(path.c_str(), X_OK) != 0) throw std::runtime_error("cannot run " + path + ": " + std::strerror(errno));
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    setpgid(0, 0);
    dup2(fds[1], STDOUT_FILENO);
    dup2(fds[1], STDERR_FILENO);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(path.c_str()));
    for (const auto& a : spec.args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(path.c_str(), argv.data());
    std::fprintf(stderr, "exec %s failed: %s\n", path.c_str(), std::strerror(errno));
    _exit(127);
  }
  setpgid(pid, pid);
  close(fds[1]);
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  Child c;
  c.name = spec.name;
  c.pid = pid;
  c.out_fd = fds[0];
  c.running = true;
  c.colour = 31 + static_cast<int>(children_.size() % 6);
  children_.push_back(std::move(c));
}

void Supervisor::drain(Child& c, bool flush_partial) {
  if (c.out_fd < 0) return;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(c.out_fd, buf, sizeof buf);
    if (n > 0) {
      c.buffer.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) {  // EOF
      close(c.out_fd);
      c.out_fd = -1;
      flush_partial = true;
    }
    break;
  }
  std::size_t pos;
  while ((pos = c.buffer.find('\n')) != std::string::npos || (flush_partial && !c.buffer.empty())) {
    const std::string line = pos == std::string::npos ? c.buffer : c.buffer.substr(0, pos);
    c.buffer.erase(0, pos == std::string::npos ? c.buffer.size() : pos + 1);
    if (colour_)
      std::printf("\033[%dm%-12s\033[0m| %s\n", c.colour, c.name.c_str(), line.c_str());
    else
      std::printf("%-12s| %s\n", c.name.c_str(), line.c_str());
  }
  std::fflush(stdout);
}

Supervisor::Exit Supervisor::describe(const Child& c, int status) const {
  Exit e{c.name, "", false};
  if (WIFEXITED(status)) {
    e.how = "exited with code " + std::to_string(WEXITSTATUS(status));
    e.clean = WEXITSTATUS(status) == 0;
  } else if (WIFSIGNALED(status)) {
    e.how = std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  }
  return e;
}

std::vector<Supervisor::Exit> Supervisor::poll(std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  for (auto& c : children_)
    if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
  if (!fds.empty()) {
    ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  } else {
    std::this_thread::sleep_for(timeout);
  }
  std::vector<Exit> exits;
  for (auto& c : children_) {
    drain(c, false);
    if (!c.running) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.running = false;
      drain(c, true);
      exits.push_back(describe(c, status));
    }
  }
  return exits;
}

std::vector<Supervisor::Exit> Supervisor::stop_all() {
  std::vector<Exit> bad;
  for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
    Child& c = *it;
    if (!c.running) continue;
    kill(c.pid, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(grace_s_);
    int status = 0;
    bool exited = false;
    while (std::chrono::steady_clock::now() < deadline) {
      drain(c, false);
      if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!exited) {
      kill(-c.pid, SIGKILL);
      waitpid(c.pid, &status, 0);
      bad.push_back({c.name, "did not stop within " + std::to_string(grace_s_) + " s and was killed", false});
    } else {
      Exit e = describe(c, status);
      if (!e.clean) bad.push_back(e);
    }
    c.running = false;
    drain(c, true);
  }
  return bad;
}

bool Supervisor::any_running() const {
  for (const auto& c : children_)
    if (c.running) return true;
  return false;
}

}  // namespace usar::launch
