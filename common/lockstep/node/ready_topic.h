#pragma once

#include <functional>
#include <memory>
#include <string>

#include "common/core/sim_time.h"
#include "common/lockstep/peer_wait.h"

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

/// The sim's side: each report, as (participant, tick, the writer it came from), for
/// OperatorGate::ready() and PeerLiveness, and each ready writer (un)matched, on Fast DDS's
/// listener thread.
class ReadyReader {
 public:
  using OnReady = std::function<void(const std::string& participant, Tick tick, const WriterKey& writer)>;
  using OnWriter = std::function<void(const WriterKey& writer, bool matched)>;
  ReadyReader(dds::Participant& p, OnReady on_ready, OnWriter on_writer);
  ~ReadyReader();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace usar::lockstep::node
