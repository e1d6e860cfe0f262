#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace usar::launch {

/// What the threads of process `pid` are doing, for the log of a service that did not exit
/// within its stop grace, read just before it is killed: one line per thread from
/// /proc/PID/task (name, state, the kernel function it waits in), then, where gdb is on PATH,
/// the user-space backtrace of every thread (`gdb -p PID -batch -ex 'thread apply all bt'`,
/// its "Thread ..." and "#N ..." lines; gdb is stopped after `gdb_limit`). Never throws: what it
/// cannot read, it says.
std::vector<std::string> thread_dump(pid_t pid, std::chrono::milliseconds gdb_limit);

}  // namespace usar::launch
