#include "sim_service/core/trial_selection.h"

#include <algorithm>
#include <cmath>

#include "common/core/params.h"

namespace usar::sim {

Selection select_trial_set(const std::vector<CandidateWorld>& c, const SelectionConfig& cfg) {
  Selection s;
  s.decisions.resize(c.size());
  std::vector<int> minima;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i].generated) {
      minima.push_back(c[i].difficulty.local_minima);
    } else {
      s.decisions[i] = {Verdict::kFailed, 0, "not generated: " + c[i].error};
    }
  }
  if (minima.empty()) return s;
  std::sort(minima.begin(), minima.end());
  const std::size_t n = minima.size();
  s.median = n % 2 ? minima[n / 2] : 0.5 * (minima[n / 2 - 1] + minima[n / 2]);
  auto in_band = [&](int m, int band) { return std::abs(m - s.median) <= band; };
  s.band = std::max(0, cfg.band);
  const int widest = minima.back() - minima.front() + 1;
  auto count = [&](int band) {
    int k = 0;
    for (const auto& w : c) k += w.generated && in_band(w.difficulty.local_minima, band) ? 1 : 0;
    return k;
  };
  while (count(s.band) < cfg.choose && s.band < widest) ++s.band;
  s.low = static_cast<int>(std::ceil(s.median - s.band));
  s.high = static_cast<int>(std::floor(s.median + s.band));

  std::vector<std::size_t> band;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (!c[i].generated) continue;
    if (in_band(c[i].difficulty.local_minima, s.band)) {
      band.push_back(i);
    } else {
      s.decisions[i] = {Verdict::kOutsideBand, 0,
                        "local minima " + std::to_string(c[i].difficulty.local_minima) + " outside " +
                            std::to_string(s.low) + ".." + std::to_string(s.high) + " (median " +
                            format_number(s.median) + " +/- " + std::to_string(s.band) + ")"};
    }
  }
  std::stable_sort(band.begin(), band.end(), [&](std::size_t a, std::size_t b) {
    const DifficultyReport &x = c[a].difficulty, &y = c[b].difficulty;
    if (x.inaccessible_voids != y.inaccessible_voids) return x.inaccessible_voids < y.inaccessible_voids;
    if (x.narrow_passages != y.narrow_passages) return x.narrow_passages < y.narrow_passages;
    if (x.clustering != y.clustering) return x.clustering < y.clustering;
    return c[a].seed < c[b].seed;
  });
  const std::size_t keep = std::min(band.size(), static_cast<std::size_t>(std::max(0, cfg.choose)));
  for (std::size_t r = 0; r < band.size(); ++r) {
    const std::size_t i = band[r];
    const DifficultyReport& d = c[i].difficulty;
    Decision& dec = s.decisions[i];
    dec.rank = static_cast<int>(r + 1);
    if (r < keep) {
      dec.verdict = Verdict::kChosen;
      dec.reason = "chosen #" + std::to_string(r + 1);
      s.chosen.push_back(i);
      continue;
    }
    // Name the first heuristic on which it is worse than the last chosen world.
    dec.verdict = Verdict::kRejectedByHeuristics;
    const DifficultyReport& last = c[band[keep - 1]].difficulty;
    if (keep == 0) {
      dec.reason = "nothing to choose";
    } else if (d.inaccessible_voids > last.inaccessible_voids) {
      dec.reason = "rank " + std::to_string(r + 1) + ": " + std::to_string(d.inaccessible_voids) +
                   " inaccessible voids (chosen have <= " + std::to_string(last.inaccessible_voids) + ")";
    } else if (d.narrow_passages > last.narrow_passages) {
      dec.reason = "rank " + std::to_string(r + 1) + ": " + std::to_string(d.narrow_passages) +
                   " narrow passages (chosen have <= " + std::to_string(last.narrow_passages) + ")";
    } else {
      dec.reason = "rank " + std::to_string(r + 1) + ": clustering " + format_number(std::round(d.clustering * 100) / 100) +
                   " (chosen <= " + format_number(std::round(last.clustering * 100) / 100) + ")";
    }
  }
  return s;
}

}  // namespace usar::sim
