#pragma once

#include <usar_idl/sensors.h>

#include <string>

#include "common/core/perception.h"

namespace usar::dds {

/// Fills a SensorFrame_ from a perception, reusing the message's storage.
void fill_frame(const std::string& robot_id, const Perception& p, usar_msgs::msg::dds_::SensorFrame_& out);

/// The inverse: a SensorFrame_ into a Perception, reusing its storage (no
/// allocation once the vectors have grown to the frame's sizes).
void from_frame(const usar_msgs::msg::dds_::SensorFrame_& m, Perception& out);

}  // namespace usar::dds
