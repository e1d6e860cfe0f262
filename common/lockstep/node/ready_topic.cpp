#include "common/lockstep/node/ready_topic.h"

#include <usar_idl/simPubSubTypes.h>

#include "common/dds/endpoint.h"

namespace usar::lockstep::node {

namespace msg = usar_msgs::msg::dds_;

struct ReadyWriter::Impl {
  dds::Writer<msg::LockstepReady_PubSubType> writer;
  msg::LockstepReady_ sample;
  Impl(dds::Participant& p, std::string participant) : writer(p, dds::topic::kLockstepReady) {
    sample.participant(std::move(participant));
  }
};

ReadyWriter::ReadyWriter(dds::Participant& p, std::string participant)
    : impl_(std::make_unique<Impl>(p, std::move(participant))) {}
ReadyWriter::~ReadyWriter() = default;

bool ReadyWriter::ready(Tick t) {
  impl_->sample.tick(t);
  return impl_->writer.write(impl_->sample);
}

struct ReadyReader::Impl {
  dds::Reader<msg::LockstepReady_PubSubType> reader;
  static dds::Reader<msg::LockstepReady_PubSubType>::Options options(
      std::function<void(const std::string&, Tick)> on_ready) {
    dds::Reader<msg::LockstepReady_PubSubType>::Options o;
    o.on_sample = [f = std::move(on_ready)](const msg::LockstepReady_& r, const auto&) { f(r.participant(), r.tick()); };
    return o;
  }
  Impl(dds::Participant& p, std::function<void(const std::string&, Tick)> on_ready)
      : reader(p, dds::topic::kLockstepReady, options(std::move(on_ready))) {}
};

ReadyReader::ReadyReader(dds::Participant& p, std::function<void(const std::string&, Tick)> on_ready)
    : impl_(std::make_unique<Impl>(p, std::move(on_ready))) {}
ReadyReader::~ReadyReader() = default;

}  // namespace usar::lockstep::node
