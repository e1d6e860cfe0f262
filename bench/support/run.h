#pragma once

#include <filesystem>

namespace usar::bench {

/// The build folder of this bench binary (build/bench/NAME -> build), from /proc/self/exe: the
/// services it starts are in its bin/.
std::filesystem::path build_dir();

/// USAR_DOMAIN from the environment (ctest sets it per test), else `fallback`.
int domain_from_env(int fallback);

}  // namespace usar::bench
