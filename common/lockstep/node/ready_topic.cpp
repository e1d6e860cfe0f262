#include "common/lockstep/node/ready_topic.h"

#include <usar_idl/simPubSubTypes.h>

#include "common/dds/endpoint.h"
#include "common/dds/handle_key.h"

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
  static dds::Reader<msg::LockstepReady_PubSubType>::Options options(OnReady on_ready, OnWriter on_writer) {
    dds::Reader<msg::LockstepReady_PubSubType>::Options o;
    o.on_sample = [f = std::move(on_ready)](const msg::LockstepReady_& r, const auto& info) {
      f(r.participant(), r.tick(), dds::handle_key(info.publication_handle));
    };
    o.on_match_status = [f = std::move(on_writer)](const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) {
      f(dds::handle_key(s.last_publication_handle), s.current_count_change > 0);
    };
    return o;
  }
  Impl(dds::Participant& p, OnReady on_ready, OnWriter on_writer)
      : reader(p, dds::topic::kLockstepReady, options(std::move(on_ready), std::move(on_writer))) {}
};

ReadyReader::ReadyReader(dds::Participant& p, OnReady on_ready, OnWriter on_writer)
    : impl_(std::make_unique<Impl>(p, std::move(on_ready), std::move(on_writer))) {}
ReadyReader::~ReadyReader() = default;

}  // namespace usar::lockstep::node
