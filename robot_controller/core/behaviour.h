#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/controller_config.h"
#include "robot_controller/core/schemas/motor_schema.h"

namespace usar::controller {

/// The most motor schemas one behaviour may hold (fixed so a tick never allocates).
inline constexpr int kMaxSchemasPerBehaviour = 16;
/// The most behaviours one robot may hold.
inline constexpr int kMaxBehaviours = 64;

/// One schema's contribution in the last tick (for the robot's status).
struct SchemaOutput {
  std::string name;     ///< instance name
  std::string type;
  double gain = 0.0;
  ActionVector vector;  ///< after the gain (eq. 3.2)
};

/// The outcome of an operator's edit: accepted, or refused with a sentence a person can act on.
struct EditResult {
  bool ok = true;
  std::string reason;
  static EditResult accepted() { return {}; }
  static EditResult refused(std::string why) { return {false, std::move(why)}; }
};

/// A behaviour (thesis 4.6): a named set of motor schemas, each with its gain;
/// its action vector is the sum of the schemas' gained vectors (eq. 3.2-3.4).
class Behaviour {
 public:
  /// Throws std::invalid_argument if a schema is invalid (check_schema).
  Behaviour(const BehaviourConfig& cfg, std::uint64_t seed);

  const std::string& name() const { return name_; }
  int size() const { return static_cast<int>(slots_.size()); }
  BehaviourConfig config() const;

  /// Called in the control loop: updates every schema, fills `out[0 .. size())`
  /// (which must hold kMaxSchemasPerBehaviour entries) and returns the sum.
  /// Non-finite schema vectors are left out of the sum (and reported as they are).
  ActionVector evaluate(const SchemaContext& ctx, std::vector<SchemaOutput>& out);

  EditResult add_schema(const std::string& name, const std::string& type);
  EditResult remove_schema(const std::string& name);
  /// `param` is "gain" or one of the schema type's parameters; checked against its range.
  EditResult set_param(const std::string& schema, const std::string& param, double value);

 private:
  struct Slot {
    SchemaConfig config;
    std::unique_ptr<MotorSchema> schema;
  };
  Slot* find(const std::string& name);
  std::string name_;
  std::uint64_t seed_;
  std::vector<Slot> slots_;
};

/// A robot's behaviours and the active one (the behaviour the robot runs while
/// exploring; the FSM switches to its approach behaviour when it approaches an
/// object of interest). Every edit is checked first and then applied whole, or
/// refused with a reason and nothing changed.
class BehaviourSet {
 public:
  /// `required` names behaviours that may not be removed (the FSM's approach
  /// behaviour). Throws std::invalid_argument listing every problem.
  BehaviourSet(const std::vector<BehaviourConfig>& behaviours, const std::string& active, std::uint64_t seed,
               std::vector<std::string> required);

  /// Problems with a whole set (empty = valid): names, schemas, duplicates, the active and required behaviours.
  static std::vector<std::string> check(const std::vector<BehaviourConfig>& behaviours, const std::string& active,
                                        const std::vector<std::string>& required);

  Behaviour* find(const std::string& name);
  Behaviour& active() { return *behaviours_[active_]; }
  const std::string& active_name() const { return behaviours_[active_]->name(); }
  /// +1 per accepted change (published in BehaviourSet_).
  std::uint32_t revision() const { return revision_; }
  std::vector<BehaviourConfig> configs() const;
  std::vector<std::string> names() const;

  EditResult switch_to(const std::string& name);
  EditResult add_behaviour(const BehaviourConfig& b);
  EditResult remove_behaviour(const std::string& name);
  EditResult add_schema(const std::string& behaviour, const std::string& schema, const std::string& type);
  EditResult remove_schema(const std::string& behaviour, const std::string& schema);
  EditResult set_param(const std::string& behaviour, const std::string& schema, const std::string& param, double value);
  /// Replaces the whole set (BEHAVIOUR_LOAD).
  EditResult replace(const std::vector<BehaviourConfig>& behaviours, const std::string& active);

 private:
  EditResult done(EditResult r) {
    if (r.ok) ++revision_;
    return r;
  }
  std::string known() const;
  std::uint64_t seed_;
  std::vector<std::string> required_;
  std::vector<std::unique_ptr<Behaviour>> behaviours_;
  std::size_t active_ = 0;
  std::uint32_t revision_ = 1;
};

}  // namespace usar::controller
