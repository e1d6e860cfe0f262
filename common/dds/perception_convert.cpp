#include "common/dds/perception_convert.h"

#include "common/dds/convert.h"

namespace usar::dds {

namespace msg = usar_msgs::msg::dds_;

namespace {

msg::BlobColour_ to_msg(BlobColour c) {
  switch (c) {
    case BlobColour::kRed: return msg::BLOB_RED;
    case BlobColour::kGreen: return msg::BLOB_GREEN;
    case BlobColour::kBlue: return msg::BLOB_BLUE;
    case BlobColour::kAmbiguous: return msg::BLOB_AMBIGUOUS;
  }
  return msg::BLOB_AMBIGUOUS;
}

BlobColour from_msg(msg::BlobColour_ c) {
  switch (c) {
    case msg::BLOB_RED: return BlobColour::kRed;
    case msg::BLOB_GREEN: return BlobColour::kGreen;
    case msg::BLOB_BLUE: return BlobColour::kBlue;
    default: return BlobColour::kAmbiguous;
  }
}

}  // namespace

void fill_frame(const std::string& robot_id, const Perception& p, msg::SensorFrame_& out) {
  out.robot_id(robot_id);
  out.tick(p.tick);
  out.stamp(dds::to_msg(p.stamp));
  out.odom().pose(dds::to_msg(p.pose));
  out.odom().linear(p.linear);
  out.odom().angular(p.angular);
  auto& l = out.laser();
  l.angle_min(static_cast<float>(p.laser.angle_min));
  l.angle_increment(static_cast<float>(p.laser.angle_increment));
  l.range_min(static_cast<float>(p.laser.range_min));
  l.range_max(static_cast<float>(p.laser.range_max));
  l.ranges().assign(p.laser.ranges.begin(), p.laser.ranges.end());
  out.blobs().resize(p.blobs.size());
  for (std::size_t i = 0; i < p.blobs.size(); ++i) {
    auto& b = out.blobs()[i];
    b.colour(to_msg(p.blobs[i].colour));
    b.bearing(static_cast<float>(p.blobs[i].bearing));
    b.range(static_cast<float>(p.blobs[i].range));
    b.angular_width(static_cast<float>(p.blobs[i].angular_width));
    b.angular_height(static_cast<float>(p.blobs[i].angular_height));
  }
  out.fiducials().resize(p.fiducials.size());
  for (std::size_t i = 0; i < p.fiducials.size(); ++i) {
    auto& f = out.fiducials()[i];
    f.id(p.fiducials[i].id);
    f.bearing(static_cast<float>(p.fiducials[i].bearing));
    f.range(static_cast<float>(p.fiducials[i].range));
  }
}

void from_frame(const msg::SensorFrame_& m, Perception& out) {
  out.tick = m.tick();
  out.stamp = dds::from_msg(m.stamp());
  out.pose = dds::from_msg(m.odom().pose());
  out.linear = m.odom().linear();
  out.angular = m.odom().angular();
  out.laser.angle_min = m.laser().angle_min();
  out.laser.angle_increment = m.laser().angle_increment();
  out.laser.range_min = m.laser().range_min();
  out.laser.range_max = m.laser().range_max();
  out.laser.ranges.assign(m.laser().ranges().begin(), m.laser().ranges().end());
  out.blobs.resize(m.blobs().size());
  for (std::size_t i = 0; i < m.blobs().size(); ++i) {
    const auto& b = m.blobs()[i];
    out.blobs[i] = Blob{from_msg(b.colour()), b.bearing(), b.range(), b.angular_width(), b.angular_height()};
  }
  out.fiducials.resize(m.fiducials().size());
  for (std::size_t i = 0; i < m.fiducials().size(); ++i) {
    const auto& f = m.fiducials()[i];
    out.fiducials[i] = FiducialReading{f.id(), f.bearing(), f.range()};
  }
}

}  // namespace usar::dds
