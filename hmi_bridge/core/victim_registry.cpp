#include "hmi_bridge/core/victim_registry.h"

#include <algorithm>
#include <cmath>

namespace usar::bridge {
namespace {

/// Cell coordinates beyond this (in cells) are not filed in the grid: they would not pack into
/// 32 bits with the query's margin. A record there is checked against every candidate instead.
constexpr double kMaxCell = 1e9;

/// The cell of coordinate `v`, if it is within kMaxCell (false for NaN too).
bool cell_of(double v, double cell_m, std::int64_t& out) {
  const double c = std::floor(v / cell_m);
  if (!(std::fabs(c) <= kMaxCell)) return false;
  out = static_cast<std::int64_t>(c);
  return true;
}

std::uint64_t pack(std::int64_t cx, std::int64_t cy) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) |
         static_cast<std::uint64_t>(static_cast<std::uint32_t>(cy));
}

}  // namespace

VictimRegistry::VictimRegistry(double merge_distance_m)
    : merge_(merge_distance_m), cell_m_(std::max(merge_distance_m, 0.25)) {}

VictimRegistry::VictimRegistry(const VictimRegistry& other)
    : merge_(other.merge_),
      cell_m_(other.cell_m_),
      next_id_(other.next_id_),
      revision_(other.revision_),
      records_(other.records_) {
  reindex();
}

VictimRegistry& VictimRegistry::operator=(const VictimRegistry& other) {
  if (this != &other) {
    merge_ = other.merge_;
    cell_m_ = other.cell_m_;
    next_id_ = other.next_id_;
    revision_ = other.revision_;
    records_ = other.records_;
    reindex();
  }
  return *this;
}

void VictimRegistry::reindex() {
  grid_.clear();
  far_.clear();
  for (auto& [id, r] : records_) file(&r, cell_key(r.position));
}

std::optional<std::uint64_t> VictimRegistry::cell_key(const Vec2& p) const {
  std::int64_t cx = 0, cy = 0;
  if (!cell_of(p.x(), cell_m_, cx) || !cell_of(p.y(), cell_m_, cy)) return std::nullopt;
  return pack(cx, cy);
}

void VictimRegistry::file(VictimRecord* r, std::optional<std::uint64_t> key) {
  (key ? grid_[*key] : far_).push_back(r);
}

void VictimRegistry::unfile(VictimRecord* r, std::optional<std::uint64_t> key) {
  auto cell = key ? grid_.find(*key) : grid_.end();
  std::vector<VictimRecord*>& in = key ? cell->second : far_;
  in.erase(std::find(in.begin(), in.end(), r));
  if (key && in.empty()) grid_.erase(cell);
}

VictimRecord* VictimRegistry::nearest(const Vec2& p) {
  VictimRecord* best = nullptr;
  double best_d = merge_;
  // Equal to the scan of every record in id order keeping each d <= the best so far: the nearest,
  // and of equally near ones the highest id (so the order records are looked at does not matter).
  const auto consider = [&](VictimRecord* r) {
    const double d = (r->position - p).norm();
    if (d < best_d || (d == best_d && (best == nullptr || r->id > best->id))) {
      best_d = d;
      best = r;
    }
  };
  // A record within merge_ has each coordinate within merge_ of p's; the margin covers rounding.
  const double reach = merge_ * (1 + 1e-9) + 1e-9;
  std::int64_t x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  if (!(cell_of(p.x() - reach, cell_m_, x0) && cell_of(p.x() + reach, cell_m_, x1) &&
        cell_of(p.y() - reach, cell_m_, y0) && cell_of(p.y() + reach, cell_m_, y1))) {
    for (auto& [id, r] : records_) consider(&r);  // a candidate far out: look at every record
    return best;
  }
  for (std::int64_t cx = x0; cx <= x1; ++cx)
    for (std::int64_t cy = y0; cy <= y1; ++cy) {
      const auto cell = grid_.find(pack(cx, cy));
      if (cell == grid_.end()) continue;
      for (VictimRecord* r : cell->second) consider(r);
    }
  for (VictimRecord* r : far_) consider(r);
  return best;
}

std::vector<std::uint32_t> VictimRegistry::on_candidates(const std::string& robot, const std::vector<Candidate>& cs,
                                                         SimTime now) {
  std::vector<std::uint32_t> changed;
  for (const Candidate& c : cs) {
    if (!std::isfinite(c.position.x()) || !std::isfinite(c.position.y())) continue;
    VictimRecord* best = nearest(c.position);
    bool dirty = false;
    if (best == nullptr) {
      VictimRecord r;
      r.id = next_id_++;
      r.position = c.position;
      r.first_seen_by = robot;
      r.first_seen = now;
      r.sightings = 1;
      best = &(records_[r.id] = r);
      file(best, cell_key(best->position));
      dirty = true;
    } else {
      ++best->sightings;
      const double w = 1.0 / std::min<double>(best->sightings, 50.0);
      const auto was = cell_key(best->position);
      best->position = (1 - w) * best->position + w * c.position;
      if (const auto is = cell_key(best->position); is != was) {
        unfile(best, was);
        file(best, is);
      }
    }
    if (c.classified != VictimLabel::kUnknown && best->label == VictimLabel::kUnknown) {
      best->label = c.classified;
      best->label_source = "robot";
      best->labelled_by = robot;
      best->labelled_at = now;
      dirty = true;
    }
    if (dirty && std::find(changed.begin(), changed.end(), best->id) == changed.end()) changed.push_back(best->id);
  }
  for (std::uint32_t id : changed) records_[id].revision = ++revision_;
  return changed;
}

std::optional<std::string> VictimRegistry::label(std::uint32_t id, VictimLabel label, const std::string& op,
                                                 SimTime now) {
  auto it = records_.find(id);
  if (it == records_.end()) return "no victim " + std::to_string(id) + " in the registry";
  if (label == VictimLabel::kUnknown) return "a label must be real or negative";
  VictimRecord& r = it->second;
  r.label = label;
  r.label_source = "operator";
  r.labelled_by = op;
  r.labelled_at = now;
  r.revision = ++revision_;
  return std::nullopt;
}

void VictimRegistry::restore(const std::vector<VictimRecord>& records) {
  records_.clear();
  next_id_ = 1;
  revision_ = 0;
  for (const VictimRecord& r : records) {
    records_[r.id] = r;
    next_id_ = std::max(next_id_, r.id + 1);
    revision_ = std::max(revision_, r.revision);
  }
  reindex();
}

const VictimRecord* VictimRegistry::find(std::uint32_t id) const {
  auto it = records_.find(id);
  return it == records_.end() ? nullptr : &it->second;
}

}  // namespace usar::bridge
