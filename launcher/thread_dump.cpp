#include "launcher/thread_dump.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "common/process/child_process.h"

namespace usar::launch {

namespace {

std::string first_line(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::string line;
  std::getline(in, line);
  return line;
}

// The state letter of /proc/.../stat: after the ')' that ends the thread's name.
std::string state_of(const std::filesystem::path& stat) {
  const std::string s = first_line(stat);
  const auto paren = s.rfind(')');
  return paren == std::string::npos || paren + 2 >= s.size() ? "?" : s.substr(paren + 2, 1);
}

bool backtrace_line(std::string_view line) {
  return line.rfind("Thread ", 0) == 0 || (!line.empty() && line.front() == '#');
}

}  // namespace

std::vector<std::string> thread_dump(pid_t pid, std::chrono::milliseconds gdb_limit) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  const fs::path tasks = "/proc/" + std::to_string(pid) + "/task";
  std::error_code ec;
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(tasks, ec)) dirs.push_back(e.path());
  if (ec) out.push_back("(no " + tasks.string() + ": " + ec.message() + ")");
  std::sort(dirs.begin(), dirs.end());
  for (const auto& d : dirs) {
    const std::string wchan = first_line(d / "wchan");
    out.push_back("thread " + d.filename().string() + " '" + first_line(d / "comm") + "' state " + state_of(d / "stat") +
                  ", in the kernel at " + (wchan.empty() || wchan == "0" ? std::string("-") : wchan));
  }
  try {
    process::ChildOptions o;
    o.argv = {"gdb", "-p", std::to_string(pid), "-batch", "-nx", "-ex", "thread apply all bt"};
    o.output = process::OutputMode::kLines;
    std::size_t lines = 0;
    o.on_line = [&](std::string_view line) {
      if (!backtrace_line(line)) return;
      out.emplace_back(line);
      ++lines;
    };
    process::ChildProcess gdb(std::move(o));
    const process::StopResult r = gdb.wait_or_kill(std::chrono::steady_clock::now() + gdb_limit);
    if (r.killed) out.push_back("(gdb stopped after " + std::to_string(gdb_limit.count()) + " ms)");
    else if (lines == 0) out.push_back("(gdb gave no backtrace: " + r.status.describe() + ")");
  } catch (const std::exception& e) {
    out.push_back(std::string("(no user-space backtrace: ") + e.what() + ")");
  }
  return out;
}

}  // namespace usar::launch
