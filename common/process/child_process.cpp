#include "common/process/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace usar::process {

namespace {

using Clock = std::chrono::steady_clock;

// Where a child failed before exec; sent to the parent through the error pipe.
enum class Stage : int { kOutput = 1, kWorkingDir, kExec };

struct ChildError {
  Stage stage;
  int err;
};

// pidfd_open(2) by its system call: glibc 2.36's <sys/pidfd.h> lacks C++ linkage.
int open_pidfd(pid_t pid) { return static_cast<int>(::syscall(SYS_pidfd_open, pid, 0)); }

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

std::string basename_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// This process's environment with `extra` ("KEY=VALUE") set on top, in the
// order environ has it, then the new keys.
std::vector<std::string> merged_environment(const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) env.emplace_back(*e);
  for (const auto& kv : extra) {
    const std::string key = kv.substr(0, kv.find('='));
    auto same = std::find_if(env.begin(), env.end(), [&](const std::string& e) {
      return e.compare(0, key.size(), key) == 0 && e.size() > key.size() && e[key.size()] == '=';
    });
    if (same != env.end())
      *same = kv;
    else
      env.push_back(kv);
  }
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// In the forked child: only async-signal-safe calls from here to exec.
[[noreturn]] void fail_in_child(int error_fd, Stage stage) {
  const ChildError e{stage, errno};
  ssize_t ignored = ::write(error_fd, &e, sizeof e);
  (void)ignored;
  _exit(127);
}

}  // namespace

std::string ExitStatus::describe() const {
  if (exited) return "exited with code " + std::to_string(code);
  const char* what = strsignal(signal);
  return "killed by signal " + std::to_string(signal) + " (" + (what ? what : "unknown") + ")";
}

ChildProcess::ChildProcess(ChildOptions options) : options_(std::move(options)) {
  if (options_.argv.empty() || options_.argv[0].empty()) throw std::runtime_error("ChildProcess: no program given");
  if (options_.output == OutputMode::kFile && options_.output_file.empty())
    throw std::runtime_error("ChildProcess: output to a file, but no file given for " + options_.argv[0]);
  name_ = basename_of(options_.argv[0]);
  const std::string& program = options_.argv[0];

  // Everything the child needs is prepared here: after fork() it may not allocate.
  std::vector<std::string> args = options_.argv;
  std::vector<std::string> env = merged_environment(options_.env);
  std::vector<char*> argv_p = pointers(args), env_p = pointers(env);

  int out_fd = -1;
  int pipe_fds[2] = {-1, -1};
  if (options_.output == OutputMode::kFile) {
    out_fd = ::open(options_.output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out_fd < 0)
      throw std::runtime_error("cannot write the output of " + program + " to '" + options_.output_file +
                               "': " + std::strerror(errno));
  } else if (options_.output == OutputMode::kLines) {
    if (::pipe2(pipe_fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    out_fd = pipe_fds[1];
  }
  int error_pipe[2];
  if (::pipe2(error_pipe, O_CLOEXEC) != 0) {
    const int err = errno;
    close_fd(out_fd);
    close_fd(pipe_fds[0]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(err));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    close_fd(out_fd);
    close_fd(pipe_fds[0]);
    close_fd(error_pipe[0]);
    close_fd(error_pipe[1]);
    throw std::runtime_error("cannot start " + program + ": fork: " + std::strerror(err));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) _exit(127);  // the parent died before prctl took effect
    sigset_t mask;
    sigemptyset(&mask);
    if (options_.block_stop_signals) {
      sigaddset(&mask, SIGTERM);
      sigaddset(&mask, SIGINT);
    }
    ::sigprocmask(SIG_SETMASK, &mask, nullptr);  // kept across exec
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    if (out_fd >= 0) {
      if (::dup2(out_fd, STDOUT_FILENO) < 0 || ::dup2(out_fd, STDERR_FILENO) < 0)
        fail_in_child(error_pipe[1], Stage::kOutput);
    }
    if (options_.core_dumps) {
      const rlimit core{RLIM_INFINITY, RLIM_INFINITY};
      ::setrlimit(RLIMIT_CORE, &core);
    }
    if (!options_.working_dir.empty() && ::chdir(options_.working_dir.c_str()) != 0)
      fail_in_child(error_pipe[1], Stage::kWorkingDir);
    ::execvpe(argv_p[0], argv_p.data(), env_p.data());
    fail_in_child(error_pipe[1], Stage::kExec);
  }
  ::setpgid(pid, pid);  // also here, so the group exists before the parent signals it
  pid_ = pid;
  close_fd(error_pipe[1]);
  if (options_.output == OutputMode::kFile) close_fd(out_fd);
  if (options_.output == OutputMode::kLines) {
    close_fd(pipe_fds[1]);
    out_fd_ = pipe_fds[0];
    ::fcntl(out_fd_, F_SETFL, ::fcntl(out_fd_, F_GETFL) | O_NONBLOCK);
  }

  // The error pipe closes at exec (success) or carries why the child could not get there.
  ChildError e{};
  ssize_t n;
  do {
    n = ::read(error_pipe[0], &e, sizeof e);
  } while (n < 0 && errno == EINTR);
  close_fd(error_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof e)) {
    reap_blocking();
    close_fds();
    switch (e.stage) {
      case Stage::kOutput:
        throw std::runtime_error("cannot redirect the output of " + program + ": " + std::strerror(e.err));
      case Stage::kWorkingDir:
        throw std::runtime_error("cannot start " + program + " in '" + options_.working_dir +
                                 "': " + std::strerror(e.err));
      case Stage::kExec:
        throw std::runtime_error("cannot run " + program + ": " + std::strerror(e.err));
    }
  }
  pidfd_ = open_pidfd(pid_);  // close-on-exec; -1 (ENOSYS) on old kernels, where waits poll instead
}

ChildProcess::~ChildProcess() {
  if (!status_) stop(options_.stop_grace);
  close_fds();
}

void ChildProcess::close_fds() {
  close_fd(pidfd_);
  close_fd(out_fd_);
}

void ChildProcess::finish(int wait_status) {
  ExitStatus s;
  if (WIFEXITED(wait_status)) {
    s.exited = true;
    s.code = WEXITSTATUS(wait_status);
  } else if (WIFSIGNALED(wait_status)) {
    s.signal = WTERMSIG(wait_status);
  }
  status_ = s;
  drain(true);
  close_fds();
}

bool ChildProcess::try_reap() {
  if (status_) return true;
  // Seen exited but not yet reaped, the leader still holds its process group's
  // id, so what is left of the group can be killed without hitting a stranger.
  siginfo_t info{};
  if (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOHANG | WNOWAIT) != 0 || info.si_pid != pid_)
    return false;
  ::kill(-pid_, SIGKILL);
  int st = 0;
  while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
  }
  finish(st);
  return true;
}

void ChildProcess::reap_blocking() {
  siginfo_t info{};
  while (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOWAIT) != 0 && errno == EINTR) {
  }
  try_reap();
}

bool ChildProcess::running() {
  if (status_) return false;
  read_output();
  return !try_reap();
}

void ChildProcess::signal(int sig) {
  if (!status_) ::kill(pid_, sig);
}

std::optional<ExitStatus> ChildProcess::wait(std::chrono::milliseconds timeout) {
  return wait_until(Clock::now() + timeout);
}

std::optional<ExitStatus> ChildProcess::wait_until(Clock::time_point deadline) {
  while (!try_reap()) {
    const auto now = Clock::now();
    if (now >= deadline) return std::nullopt;
    wait_any({this}, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) +
                         std::chrono::milliseconds(1));
  }
  return status_;
}

void ChildProcess::request_stop() {
  if (status_) return;
  ::kill(pid_, SIGCONT);
  ::kill(pid_, SIGTERM);
}

StopResult ChildProcess::wait_or_kill(Clock::time_point deadline) {
  StopResult r;
  if (!wait_until(deadline)) {
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
    reap_blocking();
    r.killed = true;
  }
  r.status = *status_;
  return r;
}

StopResult ChildProcess::stop(std::chrono::milliseconds grace) {
  request_stop();
  return wait_or_kill(Clock::now() + grace);
}

void ChildProcess::read_output() { drain(false); }

void ChildProcess::drain(bool at_exit) {
  if (out_fd_ < 0) return;
  char buf[4096];
  bool eof = false;
  for (;;) {
    const ssize_t n = ::read(out_fd_, buf, sizeof buf);
    if (n > 0) {
      partial_.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    eof = n == 0;
    break;
  }
  std::size_t start = 0;
  for (std::size_t nl; (nl = partial_.find('\n', start)) != std::string::npos; start = nl + 1)
    if (options_.on_line) options_.on_line(std::string_view(partial_).substr(start, nl - start));
  partial_.erase(0, start);
  if (eof || at_exit) {
    if (!partial_.empty() && options_.on_line) options_.on_line(partial_);
    partial_.clear();
    close_fd(out_fd_);
  }
}

void wait_any(const std::vector<ChildProcess*>& children, std::chrono::milliseconds timeout) {
  std::vector<pollfd> fds;
  bool all_pollable = true;
  for (const ChildProcess* c : children) {
    if (c->status_) continue;
    if (c->out_fd_ >= 0) fds.push_back({c->out_fd_, POLLIN, 0});
    if (c->pidfd_ >= 0)
      fds.push_back({c->pidfd_, POLLIN, 0});
    else
      all_pollable = false;
  }
  // Without pidfds an exit is no event: look again every 10 ms.
  const auto slice = all_pollable ? timeout : std::min(timeout, std::chrono::milliseconds(10));
  if (fds.empty())
    std::this_thread::sleep_for(slice);
  else
    ::poll(fds.data(), fds.size(), static_cast<int>(std::clamp<std::int64_t>(slice.count(), 0, INT_MAX)));
  for (ChildProcess* c : children) c->read_output();
}

}  // namespace usar::process
