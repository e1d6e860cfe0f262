#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace usar::sim {

/// Secure profile (docs/security.md, "A controller only for its own robots"): robot i's
/// velocity commands are read from robot i's own DDS partition, which only the controller
/// identity hosting robot i may write to. A sample read there whose key names another robot is
/// refused: otherwise a controller could command any robot by writing that robot's id into a
/// sample of its own partition (DDS Security checks topics and partitions, not keys).
class PartitionGuard {
 public:
  enum class Verdict {
    kAccept,       ///< the sample names the partition's own robot
    kRefuseFirst,  ///< refused, the first time this partition carried a foreign sample: log it
    kRefuse,       ///< refused again (counted, not logged)
  };

  /// Guards the partitions of `robots` robots (indices 0..robots-1).
  explicit PartitionGuard(std::size_t robots) : refused_(robots, 0) {}

  /// Judges a command read from robot `partition_robot`'s partition that names robot
  /// `named_robot` (its index, or -1 for an id the world does not have). Called under the
  /// caller's lock; never throws or allocates.
  Verdict check(std::size_t partition_robot, int named_robot) {
    if (partition_robot >= refused_.size()) return Verdict::kRefuse;
    if (named_robot >= 0 && static_cast<std::size_t>(named_robot) == partition_robot) return Verdict::kAccept;
    ++total_;
    return ++refused_[partition_robot] == 1 ? Verdict::kRefuseFirst : Verdict::kRefuse;
  }

  /// Samples refused from robot `partition_robot`'s partition so far.
  std::uint64_t refused(std::size_t partition_robot) const {
    return partition_robot < refused_.size() ? refused_[partition_robot] : 0;
  }
  /// Samples refused from every partition so far.
  std::uint64_t refused_total() const { return total_; }

 private:
  std::vector<std::uint64_t> refused_;
  std::uint64_t total_ = 0;
};

}  // namespace usar::sim
