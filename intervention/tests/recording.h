#pragma once

// Test support: perception sequences for recogniser tests, recorded from the
// real simulation (usar_record_perception) or built by hand.

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "intervention/core/alert_manager.h"
#include "intervention/core/intervention_service.h"
#include "intervention/core/perception_memory.h"
#include "intervention/core/recogniser.h"
#include "intervention/core/recogniser_types.h"
#include "tests/support/process.h"

namespace usar::intervention::test {

/// A file under intervention/tests/data.
inline std::string data_file(const std::string& name) {
  return usar::testing::source_dir() + "/intervention/tests/data/" + name;
}

/// One row of a usar_record_perception CSV, as the service's own inputs: a sensor frame ("F")
/// or the command that answered the frame of its tick ("C").
struct RecordedRow {
  bool is_frame = false;
  FrameInput frame;      ///< is_frame
  CommandInput command;  ///< !is_frame
  Tick tick() const { return is_frame ? frame.tick : command.tick; }
  const std::string& robot() const { return is_frame ? frame.robot_id : command.robot_id; }
};

/// Every row of a recording, in file order (comments and empty lines skipped). A row that is
/// neither a whole frame (10 columns) nor a whole command (5) is an error in the test data.
inline std::vector<RecordedRow> read_recording(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read recording " + path);
  std::vector<RecordedRow> rows;
  int n = 0;
  for (std::string line; std::getline(f, line);) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> col;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) col.push_back(c);
    if (line.back() == ',') col.push_back("");
    RecordedRow r;
    if (col[0] == "F" && col.size() >= 10) {
      r.is_frame = true;
      FrameInput& in = r.frame;
      in.robot_id = col[1];
      in.tick = std::stoull(col[2]);
      in.stamp = SimTime{std::stoll(col[3])};
      in.pose = Pose2D{std::stod(col[4]), std::stod(col[5]), std::stod(col[6])};
      in.linear = std::stod(col[7]);
      in.angular = std::stod(col[8]);
      std::stringstream fs(col[9]);
      for (std::string id; std::getline(fs, id, ';');)
        if (!id.empty()) in.fiducials.push_back(static_cast<std::uint32_t>(std::stoul(id)));
    } else if (col[0] == "C" && col.size() >= 5) {
      r.command = CommandInput{col[1], std::stoull(col[2]), Velocity{std::stod(col[3]), std::stod(col[4])}};
    } else {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": neither a frame (F, 10 columns) nor a command (C, 5)");
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

/// One robot's cycles from a usar_record_perception CSV, each with the
/// command that answered it (if one was recorded), in tick order.
inline std::vector<MemoryCycle> load_cycles(const std::string& path, const std::string& robot) {
  std::map<Tick, MemoryCycle> frames;
  std::map<Tick, Velocity> commands;
  for (const RecordedRow& r : read_recording(path)) {
    if (r.robot() != robot) continue;
    if (r.is_frame)
      frames[r.frame.tick] = memory_cycle(r.frame);
    else
      commands[r.command.tick] = r.command.velocity;
  }
  std::vector<MemoryCycle> out;
  for (auto& [tick, c] : frames) {
    auto it = commands.find(tick);
    if (it != commands.end()) {
      c.commanded = it->second;
      c.has_command = true;
    }
    out.push_back(c);
  }
  return out;
}

/// Builds cycles by hand: 10 Hz, a robot moving as told.
class Sequence {
 public:
  explicit Sequence(Pose2D start = {}, double dt = 0.1) : pose_(start), dt_(dt) {}

  /// One cycle: the robot is at the current pose (plus `jitter` metres along
  /// x), commanded `cmd`; it then actually moves with `actual` (m/s, rad/s)
  /// for one tick. `measured` is the odometry forward speed reported this cycle.
  Sequence& cycle(Velocity cmd, Velocity actual, double measured = NAN, std::vector<std::uint32_t> fiducials = {},
                  double jitter = 0.0) {
    MemoryCycle c;
    c.tick = tick_;
    c.stamp = SimTime::from_seconds(static_cast<double>(tick_) * dt_);
    c.pose = pose_;
    c.pose.x += jitter;
    c.measured_linear = std::isnan(measured) ? last_actual_.linear : measured;
    c.measured_angular = last_actual_.angular;
    c.commanded = cmd;
    c.has_command = true;
    c.fiducials = std::move(fiducials);
    cycles_.push_back(c);
    // move
    pose_.x += actual.linear * dt_ * std::cos(pose_.theta);
    pose_.y += actual.linear * dt_ * std::sin(pose_.theta);
    pose_.theta += actual.angular * dt_;
    last_actual_ = actual;
    ++tick_;
    return *this;
  }
  Sequence& repeat(int n, Velocity cmd, Velocity actual) {
    for (int i = 0; i < n; ++i) cycle(cmd, actual);
    return *this;
  }
  const std::vector<MemoryCycle>& cycles() const { return cycles_; }

 private:
  Pose2D pose_;
  double dt_;
  Tick tick_ = 0;
  Velocity last_actual_;
  std::vector<MemoryCycle> cycles_;
};

/// A verdict by hand.
inline Verdict verdict(bool active, const std::string& message = {}, std::vector<Evidence> evidence = {},
                       std::vector<std::uint64_t> escalate = {}) {
  Verdict v;
  v.active = active;
  v.message = message;
  v.evidence = std::move(evidence);
  v.escalate = std::move(escalate);
  return v;
}

/// A recogniser of `type` with the default parameters, `overrides` applied.
inline RecogniserConfig config_of(const std::string& type, const std::vector<std::pair<std::string, double>>& overrides = {}) {
  for (RecogniserConfig c : default_recognisers()) {
    if (c.type != type) continue;
    for (const auto& [k, v] : overrides) c.params.set(k, v);
    return c;
  }
  throw std::runtime_error("no recogniser type " + type);
}

/// What a recogniser said each cycle, and the alerts its hysteresis made of it.
struct Replay {
  std::vector<Tick> ticks;
  std::vector<bool> active;
  std::vector<Verdict> verdicts;
  std::vector<AlertEvent> events;

  int active_count() const {
    int n = 0;
    for (bool a : active) n += a ? 1 : 0;
    return n;
  }
  /// Tick of the first cycle the condition held (or -1).
  long long first_active() const {
    for (std::size_t i = 0; i < active.size(); ++i)
      if (active[i]) return static_cast<long long>(ticks[i]);
    return -1;
  }
  std::vector<const AlertEvent*> of(AlertEventKind k) const {
    std::vector<const AlertEvent*> out;
    for (const auto& e : events)
      if (e.kind == k) out.push_back(&e);
    return out;
  }
};

/// Feeds `cycles` one by one into a perception memory of `depth`, evaluates
/// the recogniser `cfg` configures after each, and runs its verdicts through
/// an AlertManager. `before_eval` may edit the memory and shared knowledge
/// before each evaluation (index of the cycle).
inline Replay replay(const RecogniserConfig& cfg, const std::vector<MemoryCycle>& cycles, std::size_t depth = 5,
                     const std::function<void(std::size_t, PerceptionMemory&, SharedKnowledge&)>& before_eval = {},
                     SharedKnowledge shared = {}) {
  auto r = make_recogniser(cfg);
  PerceptionMemory m("robot_1", std::max(depth, r->cycles_needed()));
  AlertManager alerts;
  Replay out;
  const RecogniserEffect effect = find_recogniser_type(cfg.type)->effect;
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    m.push(cycles[i]);
    shared.now = cycles[i].stamp;
    shared.tick = cycles[i].tick;
    if (before_eval) before_eval(i, m, shared);
    m.open_alerts.clear();
    for (const Alert* a : alerts.open_alerts("robot_1"))
      m.open_alerts.push_back({a->id, a->recogniser, a->kind, a->severity, a->raised_at, false});
    const Verdict v = r->evaluate(m, shared);
    out.ticks.push_back(cycles[i].tick);
    out.active.push_back(v.active);
    out.verdicts.push_back(v);
    alerts.update("robot_1", cfg, effect, v, cycles[i].tick, cycles[i].stamp, out.events);
  }
  return out;
}

}  // namespace usar::intervention::test
