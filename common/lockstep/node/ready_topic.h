#pragma once

#include <functional>
#include <memory>
#include <string>

#include "common/core/sim_time.h"

namespace usar::dds {
class Participant;
}

namespace usar::lockstep::node {

/// An operator's side of the sim's OperatorGate: reports its decision ticks ready on
/// rt/usar/lockstep/ready (it saw the tick, acted, and every command it sent was answered).
class ReadyWriter {
 public:
  /// `participant`: the name the gate counts this operator by (its operator id).
  ReadyWriter(dds::Participant& p, std::string participant);
  ~ReadyWriter();
  /// Reports tick `t` ready; false if Fast DDS refused the sample.
  bool ready(Tick t);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The sim's side: each report, as (participant, tick), for OperatorGate::ready(), on Fast DDS's
/// listener thread.
class ReadyReader {
 public:
  ReadyReader(dds::Participant& p, std::function<void(const std::string& participant, Tick tick)> on_ready);
  ~ReadyReader();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::lockstep::node
