// usar_lockstep_diff: where two runs of the same lockstep trial first differ, from the per-tick
// digests their processes wrote (sim.clock.lockstep_digest_dir; usar_trials --digest writes them
// to DIR/digests/<trial>/). Prints the first tick, the process and the input that differ.
//
//   usar_lockstep_diff [--tick-s S] A B
//     A, B: two trials' digest folders (each with <process>.digest files), or two usar_trials
//     --out folders (every trial both have under digests/ is compared, one line each).
//   Exit 0: the same; 1: a difference; 2: a bad command line or nothing to compare.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "common/lockstep/tick_digest.h"

namespace {

namespace fs = std::filesystem;
using usar::lockstep::DigestLine;

constexpr const char* kUsage =
    "usage: usar_lockstep_diff [--tick-s S] A B\n"
    "  A, B: two trials' digest folders (<process>.digest files), or two usar_trials --out folders\n"
    "  run with --digest (each trial under digests/ is compared). Prints where they first differ.";

std::vector<DigestLine> read_folder(const fs::path& dir) {
  std::vector<DigestLine> all;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".digest") continue;
    std::ifstream in(e.path());
    for (auto& l : usar::lockstep::read_digest_lines(in)) all.push_back(std::move(l));
  }
  return all;
}

bool has_digests(const fs::path& dir) {
  if (!fs::is_directory(dir)) return false;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".digest") return true;
  return false;
}

/// 0: the same, 1: a difference.
int compare(const std::string& name, const fs::path& a, const fs::path& b, double tick_s) {
  const auto d = usar::lockstep::first_divergence(read_folder(a), read_folder(b));
  std::cout << (name.empty() ? "" : name + ": ") << (d ? usar::lockstep::describe(*d, tick_s) : "the same") << "\n";
  return d ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  double tick_s = 0.1;
  std::vector<std::string> dirs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage << "\n";
      return 0;
    }
    if (a == "--tick-s" && i + 1 < argc) {
      try {
        tick_s = std::stod(argv[++i]);
      } catch (const std::exception&) {
        std::cerr << "usar_lockstep_diff: --tick-s '" << argv[i] << "' is not a number\n";
        return 2;
      }
      continue;
    }
    dirs.push_back(a);
  }
  if (dirs.size() != 2) {
    std::cerr << kUsage << "\n";
    return 2;
  }
  const fs::path a = dirs[0], b = dirs[1];
  try {
    if (has_digests(a) && has_digests(b)) return compare("", a, b, tick_s);
    const fs::path da = a / "digests", db = b / "digests";
    if (!fs::is_directory(da) || !fs::is_directory(db)) {
      std::cerr << "usar_lockstep_diff: " << a << " and " << b
                << " must both hold <process>.digest files or a digests/ folder (usar_trials --digest)\n";
      return 2;
    }
    std::set<std::string> trials;
    for (const auto& e : fs::directory_iterator(da))
      if (has_digests(e.path()) && has_digests(db / e.path().filename())) trials.insert(e.path().filename().string());
    if (trials.empty()) {
      std::cerr << "usar_lockstep_diff: no trial has digests in both " << da << " and " << db << "\n";
      return 2;
    }
    int rc = 0;
    for (const auto& t : trials) rc |= compare(t, da / t, db / t, tick_s);
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "usar_lockstep_diff: " << e.what() << "\n";
    return 2;
  }
}
