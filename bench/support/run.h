#pragma once

#include <filesystem>
#include <string>

namespace usar::bench {

/// The build folder of this bench binary (build/bench/NAME -> build), from /proc/self/exe: the
/// services it starts are in its bin/.
std::filesystem::path build_dir();

/// USAR_DOMAIN from the environment (ctest sets it per test), else `fallback`; throws
/// std::runtime_error naming the variable and its value when it is set but not a domain (0 .. 232).
int domain_from_env(int fallback);

/// A new, empty folder under TMPDIR (or /tmp), "<prefix>-XXXXXX", for the working directory of
/// the services a bench starts: their journals and state start empty, so every run is a new
/// mission (a bridge that remembers the last run's command ids would replay their verdicts).
/// Throws std::runtime_error naming the folder if it cannot be made.
std::filesystem::path fresh_run_dir(const std::string& prefix);

}  // namespace usar::bench
