#include "robot_controller/node/controller_node.h"

#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/node/node_main.h"
#include "robot_controller/core/controller.h"
#include "robot_controller/node/controller_convert.h"

namespace usar::controller {

namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

struct ControllerNode::Impl {
  struct Robot {
    Robot(const std::string& robot_id, const ControllerConfig& cfg) : id(robot_id), core(robot_id, cfg) {}
    std::string id;
    RobotController core;
    bool has_tick = false;
    Tick last_tick = 0;
    SimTime last_stamp;
    Clock::time_point last_frame_wall = Clock::now();
    bool stale_reported = false;
    msg::VelocityCommand_ cmd;
    msg::RobotStatus_ status;
  };

  const Profile& profile;
  std::vector<std::unique_ptr<Robot>> robots;
  dds::Participant participant;
  dds::Writer<msg::VelocityCommand_PubSubType> cmd_writer{participant, dds::topic::kCmdVel};
  dds::Writer<msg::RobotStatus_PubSubType> status_writer{participant, dds::topic::kStatus};
  std::unique_ptr<dds::Reader<msg::SensorFrame_PubSubType>> sensor_reader;

  std::mutex wake_mutex;
  std::condition_variable wake;
  bool data_ready = false;
  std::atomic<bool> stopping{false};
  msg::SensorFrame_ frame;
  Perception perception;

  static std::string participant_name(const std::vector<std::string>& ids) {
    return ids.size() == 1 ? "usar_controller_" + ids[0] : "usar_controller_x" + std::to_string(ids.size());
  }

  Impl(const Profile& p, const std::vector<std::string>& ids)
      : profile(p), participant(p.dds, p.qos, p.time_scale(), participant_name(ids)) {
    for (const auto& id : ids) robots.push_back(std::make_unique<Robot>(id, p.controller));
    dds::Reader<msg::SensorFrame_PubSubType>::Options opts;
    opts.on_data_ready = [this] {
      {
        std::lock_guard<std::mutex> lock(wake_mutex);
        data_ready = true;
      }
      wake.notify_one();
    };
    // Writer-side content filter: each process receives only its own robots' frames.
    opts.keys = ids;
    sensor_reader = std::make_unique<dds::Reader<msg::SensorFrame_PubSubType>>(participant, dds::topic::kSensors, opts);
  }

  Robot* find(const std::string& id) {
    for (auto& r : robots)
      if (r->id == id) return r.get();
    return nullptr;
  }

  void publish(Robot& r, const TickOutput& out, Tick tick, SimTime stamp, const Pose2D& pose, double sensor_age,
               std::uint32_t compute_us) {
    fill_command(r.id, tick, stamp, out.command, r.cmd);
    cmd_writer.write(r.cmd);
    fill_status(r.id, tick, stamp, pose, profile.controller, r.core.active_behaviour(), out, sensor_age, compute_us,
                r.status);
    status_writer.write(r.status);
  }

  void handle_frame(const msg::SensorFrame_& f) {
    Robot* r = find(f.robot_id());
    if (r == nullptr) return;
    r->last_frame_wall = Clock::now();
    r->stale_reported = false;
    if (r->has_tick && f.tick() == r->last_tick) {
      // A repeated frame (lockstep start-up): answer again with the same command.
      cmd_writer.write(r->cmd);
      return;
    }
    from_sensor_frame(f, perception);
    const auto t0 = Clock::now();
    const TickOutput& out = r->core.tick(perception);
    const auto us = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count();
    r->has_tick = true;
    r->last_tick = f.tick();
    r->last_stamp = perception.stamp;
    publish(*r, out, f.tick(), perception.stamp, perception.pose, 0.0, static_cast<std::uint32_t>(us));
  }

  // Real time only: a robot whose frames stopped gets an explicit zero command
  // and a status that says why (in lockstep the sim being slow is not an error).
  void check_stale() {
    if (profile.sim.clock.mode == sim::ClockMode::kLockstep) return;
    const double timeout_wall = profile.controller.sensor_timeout_s / profile.sim.clock.speed;
    const auto now = Clock::now();
    for (auto& r : robots) {
      const double age = std::chrono::duration<double>(now - r->last_frame_wall).count();
      if (age < timeout_wall || !r->has_tick) continue;
      TickOutput stop;
      stop.stop_reason = "sensor data stale: no frame for " + format_number(age * profile.sim.clock.speed) +
                         " s (timeout " + format_number(profile.controller.sensor_timeout_s) + " s): stopped";
      if (!r->stale_reported) log::warn("controller") << r->id << ": " << stop.stop_reason;
      r->stale_reported = true;
      publish(*r, stop, r->last_tick, r->last_stamp, dds::from_msg(r->status.pose()), age * profile.sim.clock.speed, 0);
    }
  }

  void run(double max_wall_s) {
    log::info("controller") << "hosting " << robots.size() << " robot(s)";
    const auto start = Clock::now();
    auto last_liveliness = Clock::now();
    const double lease = profile.qos.state.lease_s > 0 ? profile.qos.state.lease_s : 1.0;
    while (node::keep_running(stopping, start, max_wall_s)) {
      {
        std::unique_lock<std::mutex> lock(wake_mutex);
        wake.wait_for(lock, std::chrono::milliseconds(50), [this] { return data_ready || stopping.load(); });
        data_ready = false;
      }
      dds::Reader<msg::SensorFrame_PubSubType>::Info info;
      while (sensor_reader->take_next(frame, info)) handle_frame(frame);
      check_stale();
      if (std::chrono::duration<double>(Clock::now() - last_liveliness).count() > lease / 3) {
        status_writer.assert_liveliness();
        last_liveliness = Clock::now();
      }
    }
    log::info("controller") << "stopped";
  }
};

ControllerNode::ControllerNode(const Profile& profile, std::vector<std::string> robot_ids)
    : impl_(std::make_unique<Impl>(profile, robot_ids)) {}
ControllerNode::~ControllerNode() = default;
void ControllerNode::run(double max_wall_s) { impl_->run(max_wall_s); }
void ControllerNode::stop() {
  impl_->stopping.store(true);
  impl_->wake.notify_all();
}

}  // namespace usar::controller
