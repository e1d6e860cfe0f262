#include "intervention/core/input_backlog.h"

#include <set>
#include <string>
#include <utility>

namespace usar::intervention {

namespace {

// The key under which an input supersedes an older one of the same kind, or nothing (never dropped).
struct SupersedeKey {
  bool periodic = false;
  std::string key;
};

SupersedeKey key_of(const Input& in) {
  return std::visit(
      [](const auto& v) -> SupersedeKey {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, FrameInput> || std::is_same_v<T, CommandInput> ||
                      std::is_same_v<T, SimStateInput> || std::is_same_v<T, CandidatesInput>)
          return {true, v.robot_id};
        else if constexpr (std::is_same_v<T, StatusInput>)
          return {true, v.robot_id + '\n' + v.writer};
        else if constexpr (std::is_same_v<T, ClockInput>)
          return {true, std::string()};
        else
          return {};
      },
      in);
}

}  // namespace

BacklogConflation conflate_backlog(std::vector<Input>& batch, std::size_t limit) {
  BacklogConflation r;
  if (limit == 0 || batch.size() <= limit) {
    r.kept = batch.size();
    return r;
  }
  // From the newest back: the first of each (kind, key) seen is the one kept.
  std::set<std::pair<std::size_t, std::string>> newest;
  std::vector<bool> drop(batch.size(), false);
  for (std::size_t i = batch.size(); i-- > 0;) {
    SupersedeKey k = key_of(batch[i]);
    if (!k.periodic) continue;
    drop[i] = !newest.emplace(batch[i].index(), std::move(k.key)).second;
  }
  std::size_t out = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (drop[i]) continue;
    if (out != i) batch[out] = std::move(batch[i]);
    ++out;
  }
  r.dropped = batch.size() - out;
  batch.resize(out);
  r.kept = out;
  return r;
}

}  // namespace usar::intervention
