#pragma once
// rt/usar/victim_candidates/batch (controller.publish.candidates batch or both): a controller
// process's victim candidate lists of one tick in one VictimCandidatesBatch_ sample, each element
// exactly the robot's rt/usar/victim_candidates sample. The writer's side (CandidatesBatch) and
// the one decoding every reader uses (for_each_robot), so both ends agree on what a batch means.
#include <usar_idl/victims.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

namespace usar::dds {

/// One process's candidate lists of one tick, built in place (the steady state reuses the
/// elements' buffers). Not thread-safe: the control thread only.
class CandidatesBatch {
 public:
  /// `source`: the writer's key (VictimCandidatesBatch_.source), one per controller process.
  explicit CandidatesBatch(std::string source) { msg_.source(std::move(source)); }

  bool empty() const { return used_ == 0; }
  /// The tick of the lists added since the last clear() (meaningful when !empty()).
  std::uint64_t tick() const { return msg_.tick(); }
  /// Whether a list of tick `tick` belongs in another batch: this one holds another tick's lists.
  bool holds_other_tick(std::uint64_t tick) const { return !empty() && msg_.tick() != tick; }

  /// The next robot's element of tick `tick`'s batch, for the caller to fill as it would fill
  /// the robot's own sample. Call only if !holds_other_tick(tick) (write and clear() first).
  usar_msgs::msg::dds_::VictimCandidates_& next(std::uint64_t tick) {
    msg_.tick(tick);
    if (used_ == msg_.robots().size()) msg_.robots().emplace_back();
    return msg_.robots()[used_++];
  }
  /// The sample to write: the lists added since the last clear(), in the order they were added.
  const usar_msgs::msg::dds_::VictimCandidatesBatch_& sample() {
    msg_.robots().resize(used_);
    return msg_;
  }
  /// Empties the batch (after it was written).
  void clear() { used_ = 0; }

 private:
  usar_msgs::msg::dds_::VictimCandidatesBatch_ msg_;
  std::size_t used_ = 0;
};

/// Calls `each(const VictimCandidates_&)` for every robot's list in `batch`, in the order the
/// controller added them: the per-robot samples a reader of rt/usar/victim_candidates would
/// have taken from that process for that tick, in its write order.
template <class F>
void for_each_robot(const usar_msgs::msg::dds_::VictimCandidatesBatch_& batch, F&& each) {
  for (const auto& c : batch.robots()) each(c);
}

}  // namespace usar::dds
