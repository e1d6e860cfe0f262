// flood: one DDS participant floods the bridge with operator commands while another operator's
// waypoint commands must still be answered in time (issue 21, item 7).
//
//   flood [--seconds 10] [--rate 10000] [--calm-hz 20] [--max-p99-ms 100] [--flood-nice N] [--stages]
//         [--domain D] [--set key=value ...]
//
// Starts usar_sim, usar_controller (robot_1) and usar_bridge on USAR_DOMAIN (logs in
// $TMPDIR/flood-<domain>-*.log). Once robot_1 answers, participant "flood" writes `--rate`
// WaypointCommand_ (clear) per second for `--seconds` s as operator "flood" (same topic and robot
// as the calm operator: the worst case; clears, so what the limit admits cannot fill robot_1's
// waypoint queue and refuse the calm operator's adds for a reason that is not the flood), while participant "calm" sends one waypoint command (add or
// clear, alternately) per 1/`--calm-hz` s as operator "calm" and times each reply (the
// controller's verdict relayed by the bridge). Prints p50/p99/max of the calm replies, what the
// flood got back (admitted, refused with a reply) and the bridge's CPU.
// --stages: also reads what the bridge forwards to robot_1 (rt/usar/robot/waypoints) and robot_1's
// verdicts (rt/usar/robot/replies), on a participant of their own, and prints where each calm
// command's time went: write -> forwarded by the bridge, forwarded -> robot_1's verdict, verdict ->
// the bridge's reply (each stage p50/p99/max, plus the same for the calm commands of the worst 1 %).
// Exit 1 if a calm command was unanswered or refused by the rate limit or a full queue (starved),
// if the flood was never rate limited, got more than one refusal reply per report window or more
// commands accepted than the limit admits (burst + rate x the span in which the bridge received
// them, on its clock: usar::bridge::most_admitted(); here from the flood's first write to the
// bridge's last accepted reply to it, which can be longer than `--seconds` when the bridge's
// receive thread falls behind the flood), or if the p99
// exceeds `--max-p99-ms` (0: not checked). Other refusals of calm commands (robot_1's verdict did
// not come within hmi.reply_timeout_s on an overloaded machine) are counted and shown, not failed.
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <usar_idl/operatorPubSubTypes.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench/support/proc.h"
#include "bench/support/report.h"
#include "bench/support/run.h"
#include "bench/support/service.h"
#include "bench/support/stats.h"
#include "common/core/args.h"
#include "common/dds/endpoint.h"
#include "common/process/child_process.h"
#include "hmi_bridge/core/rate_limiter.h"
#include "system/profile/profile.h"

namespace msg = usar_msgs::msg::dds_;
namespace bench = usar::bench;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

// `program` on the default profile and `domain`, then `args`, in `run_dir` (journals and
// controller state start empty: a new mission per run), its log $TMPDIR/flood-<domain>-<program>.log.
usar::process::ChildProcess start(const std::string& program, const std::vector<std::string>& args, int domain,
                                  const std::filesystem::path& run_dir) {
  std::vector<std::string> a = bench::profile_args("default", domain);
  a.insert(a.end(), args.begin(), args.end());
  const char* tmp = std::getenv("TMPDIR");
  return bench::start_service(
      {program, a, run_dir, std::string(tmp ? tmp : "/tmp") + "/flood-" + std::to_string(domain) + "-" + program + ".log"});
}

// Every reply, by operator and command id, with its arrival time.
struct Replies {
  std::mutex m;
  std::map<std::string, std::pair<Clock::time_point, msg::CommandReply_>> calm;
  std::size_t flood_accepted = 0, flood_refused = 0, flood_rate_limited = 0;
  std::string flood_reason, flood_other_reason;
  Clock::time_point flood_last_accepted{};  ///< the flood's last accepted command arrived at the bridge before this
  std::map<std::string, Clock::time_point> calm_forwarded, calm_verdict;  ///< --stages: by command id
};

msg::WaypointCommand_ waypoint(const std::string& id, const std::string& op, bool add) {
  msg::WaypointCommand_ w;
  w.command_id(id);
  w.operator_id(op);
  w.robot_id("robot_1");
  w.action(add ? msg::WAYPOINT_ADD : msg::WAYPOINT_CLEAR);
  if (add) {
    msg::Point2D_ p;
    p.x(10.0);
    p.y(10.0);
    w.points().push_back(p);
  }
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10.0, rate = 10000.0, calm_hz = 20.0, max_p99_ms = 100.0;
  int flood_nice = 0;
  bool stages = false;
  bench::ServiceFlags flags;
  usar::cli::ArgParser parser(
      "usage: flood [--seconds 10] [--rate 10000] [--calm-hz 20] [--max-p99-ms 100] [--flood-nice N] [--stages]\n"
      "             [--domain D] [--set key=value ...]",
      "One DDS participant floods the bridge with operator commands; another operator's waypoints are timed.");
  parser.option("--seconds", "S", "flood duration", seconds)
      .option("--rate", "N", "flood commands per second", rate)
      .option("--calm-hz", "HZ", "the other operator's waypoint commands per second", calm_hz)
      .option("--max-p99-ms", "MS", "fail if the calm replies' p99 exceeds this (0: report only)", max_p99_ms)
      .option("--flood-nice", "N", "nice value of the flooding thread (as if it ran on another machine)", flood_nice)
      .flag("--stages", "also time the calm commands' stages: forwarded to robot_1, its verdict, the reply", stages);
  bench::add_service_flags(parser, flags, 91, "a profile override for usar_bridge");
  if (const auto exit_code = bench::parse_or_exit(parser, argc, argv)) return *exit_code;
  const int domain = flags.resolved_domain(91);
  std::vector<std::string> bridge_args{"--set", "hmi.foxglove.enabled=false", "--set", "hmi.http.enabled=false",
                                       "--set", "hmi.status_print_period_s=0"};
  for (const auto& s : flags.sets) bridge_args.insert(bridge_args.end(), {"--set", s});
  const std::filesystem::path run_dir = bench::fresh_run_dir("flood-" + std::to_string(domain));
  auto sim = start("usar_sim", {}, domain, run_dir);
  auto controller = start("usar_controller", {"--robots", "robot_1"}, domain, run_dir);
  auto bridge = start("usar_bridge", bridge_args, domain, run_dir);

  // The bridge's overrides too: the limits checked below are the ones the bridge runs with.
  std::vector<std::string> overrides{"dds.domain=" + std::to_string(domain)};
  overrides.insert(overrides.end(), flags.sets.begin(), flags.sets.end());
  const usar::Profile profile = usar::load_profile("default", overrides);
  usar::dds::Participant calm_p(profile.dds, profile.qos, profile.time_scale(), "flood_calm_operator");
  usar::dds::Participant flood_p(profile.dds, profile.qos, profile.time_scale(), "flood_flooder");
  usar::dds::Writer<msg::WaypointCommand_PubSubType> calm_writer(calm_p, usar::dds::topic::kOpWaypoints);
  usar::dds::Writer<msg::WaypointCommand_PubSubType> flood_writer(flood_p, usar::dds::topic::kOpWaypoints);
  Replies replies;
  usar::dds::Reader<msg::CommandReply_PubSubType>::Options ro;
  ro.on_sample = [&](const msg::CommandReply_& r, const auto&) {
    const auto now = Clock::now();
    std::lock_guard<std::mutex> l(replies.m);
    if (r.operator_id() == "calm") {
      replies.calm.emplace(r.command_id(), std::make_pair(now, r));
    } else if (r.operator_id() == "flood") {
      if (r.status() == msg::REPLY_ACCEPTED) {
        replies.flood_last_accepted = now;
        ++replies.flood_accepted;
      } else {
        ++replies.flood_refused;
        if (r.reason().rfind("rate limit:", 0) == 0) {
          ++replies.flood_rate_limited;
          replies.flood_reason = r.reason();
        } else {
          replies.flood_other_reason = r.reason();
        }
      }
    }
  };
  usar::dds::Reader<msg::CommandReply_PubSubType> reply_reader(calm_p, usar::dds::topic::kOpReplies, ro);
  // --stages: the bridge's side of the controller's topics, seen from a participant of its own.
  std::unique_ptr<usar::dds::Participant> stage_p;
  std::unique_ptr<usar::dds::Reader<msg::WaypointCommand_PubSubType>> forwarded_reader;
  std::unique_ptr<usar::dds::Reader<msg::CommandReply_PubSubType>> verdict_reader;
  if (stages) {
    stage_p = std::make_unique<usar::dds::Participant>(profile.dds, profile.qos, profile.time_scale(), "flood_stages");
    usar::dds::Reader<msg::WaypointCommand_PubSubType>::Options fo;
    fo.on_sample = [&](const msg::WaypointCommand_& w, const auto&) {
      if (w.operator_id() != "calm") return;
      const auto now = Clock::now();
      std::lock_guard<std::mutex> l(replies.m);
      replies.calm_forwarded.emplace(w.command_id(), now);
    };
    forwarded_reader = std::make_unique<usar::dds::Reader<msg::WaypointCommand_PubSubType>>(
        *stage_p, usar::dds::topic::kRobotWaypoints, fo);
    usar::dds::Reader<msg::CommandReply_PubSubType>::Options vo;
    vo.on_sample = [&](const msg::CommandReply_& r, const auto&) {
      if (r.operator_id() != "calm") return;
      const auto now = Clock::now();
      std::lock_guard<std::mutex> l(replies.m);
      replies.calm_verdict.emplace(r.command_id(), now);
    };
    verdict_reader =
        std::make_unique<usar::dds::Reader<msg::CommandReply_PubSubType>>(*stage_p, usar::dds::topic::kRobotReplies, vo);
  }

  // Ready once robot_1's controller answers a calm waypoint (resent under a new id until then).
  int calm_n = 0;
  auto answered = [&](const std::string& id) {
    std::lock_guard<std::mutex> l(replies.m);
    auto it = replies.calm.find(id);
    return it != replies.calm.end() && it->second.second.status() == msg::REPLY_ACCEPTED;
  };
  bool ready = false;
  for (const auto give_up = Clock::now() + 60s; !ready && Clock::now() < give_up;) {
    const std::string id = "warmup-" + std::to_string(++calm_n);
    calm_writer.write(waypoint(id, "calm", false));
    for (const auto next = Clock::now() + 1s; !ready && Clock::now() < next; std::this_thread::sleep_for(20ms))
      ready = answered(id);
  }
  if (!ready) {
    std::fprintf(stderr, "flood: robot_1 never answered a waypoint command (logs in $TMPDIR/flood-%d-*.log)\n", domain);
    return 1;
  }

  const double bridge_cpu0 = bench::cpu_seconds(bridge.pid());
  std::atomic<std::size_t> flood_sent{0};
  const auto flood_start = Clock::now();
  const auto flood_end = flood_start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  std::thread flooder([&] {
    // Linux: a thread's nice value is its own (setpriority on its thread id).
    if (flood_nice != 0 && setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), flood_nice) != 0)
      std::fprintf(stderr, "flood: could not set nice %d: %s\n", flood_nice, std::strerror(errno));
    // In 1-ms slots: each slot writes what the rate owes up to its end.
    std::size_t n = 0;
    for (auto slot = flood_start; slot < flood_end; slot += 1ms) {
      const double due = rate * std::chrono::duration<double>(slot + 1ms - flood_start).count();
      for (; static_cast<double>(n) < due; ++n) flood_writer.write(waypoint("flood-" + std::to_string(n), "flood", false));
      flood_sent.store(n);
      std::this_thread::sleep_until(slot + 1ms);
    }
  });
  std::vector<std::pair<std::string, Clock::time_point>> sent;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / calm_hz));
  for (auto t = flood_start + period; t < flood_end; t += period) {
    std::this_thread::sleep_until(t);
    const std::string id = "calm-" + std::to_string(++calm_n);
    sent.emplace_back(id, Clock::now());
    calm_writer.write(waypoint(id, "calm", sent.size() % 2 == 1));
  }
  flooder.join();
  const double flood_wall = std::chrono::duration<double>(Clock::now() - flood_start).count();
  const double bridge_cpu = bench::cpu_seconds(bridge.pid()) - bridge_cpu0;
  // Every calm command is answered (a verdict, or the bridge's timeout) within reply_timeout_s.
  const auto wait_end = Clock::now() + 10s;
  while (Clock::now() < wait_end) {
    std::size_t got = 0;
    {
      std::lock_guard<std::mutex> l(replies.m);
      for (const auto& [id, at] : sent) got += replies.calm.count(id);
    }
    if (got == sent.size()) break;
    std::this_thread::sleep_for(20ms);
  }

  std::vector<double> ms;
  std::size_t unanswered = 0, refused = 0, rate_limited = 0;
  std::string refusal;
  std::size_t flood_accepted = 0, flood_refused = 0, flood_rate_limited = 0;
  std::string flood_reason, flood_other_reason;
  {
    std::lock_guard<std::mutex> l(replies.m);
    for (const auto& [id, at] : sent) {
      auto it = replies.calm.find(id);
      if (it == replies.calm.end()) {
        ++unanswered;
        continue;
      }
      ms.push_back(std::chrono::duration<double, std::milli>(it->second.first - at).count());
      if (it->second.second.status() != msg::REPLY_ACCEPTED) {
        ++refused;
        refusal = it->second.second.reason();
        // Refused by the intake (its rate limit, or its queue full, OperatorIntake): starved.
        if (refusal.rfind("rate limit:", 0) == 0 || refusal.rfind("the bridge has ", 0) == 0) ++rate_limited;
      }
    }
    flood_accepted = replies.flood_accepted;
    flood_refused = replies.flood_refused;
    flood_rate_limited = replies.flood_rate_limited;
    flood_reason = replies.flood_reason;
    flood_other_reason = replies.flood_other_reason;
  }
  bench::ResultTable table("reply latency", "ms");
  table.add("calm", "calm operator's waypoint commands (sent -> reply)", bench::summarize(ms));
  if (stages) {
    // Per calm command with every stamp: the three stages; then the same for the slowest 1 %.
    struct Row {
      double total, to_forward, in_controller, to_reply;
    };
    std::vector<Row> rows;
    {
      std::lock_guard<std::mutex> l(replies.m);
      for (const auto& [id, at] : sent) {
        const auto r = replies.calm.find(id);
        const auto f = replies.calm_forwarded.find(id);
        const auto v = replies.calm_verdict.find(id);
        if (r == replies.calm.end() || f == replies.calm_forwarded.end() || v == replies.calm_verdict.end()) continue;
        auto ms_between = [](Clock::time_point a, Clock::time_point b) {
          return std::chrono::duration<double, std::milli>(b - a).count();
        };
        rows.push_back({ms_between(at, r->second.first), ms_between(at, f->second), ms_between(f->second, v->second),
                        ms_between(v->second, r->second.first)});
      }
    }
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.total > b.total; });
    const std::size_t worst = std::max<std::size_t>(1, rows.size() / 100);
    auto column = [&](double Row::*stage, std::size_t n) {
      std::vector<double> v;
      for (std::size_t i = 0; i < std::min(n, rows.size()); ++i) v.push_back(rows[i].*stage);
      return bench::summarize(v);
    };
    table.add("to_forward", "calm: written -> forwarded to robot_1 by the bridge", column(&Row::to_forward, rows.size()));
    table.add("in_controller", "calm: forwarded -> robot_1's verdict", column(&Row::in_controller, rows.size()));
    table.add("to_reply", "calm: robot_1's verdict -> the bridge's reply", column(&Row::to_reply, rows.size()));
    table.add("worst_to_forward", "slowest 1 %: written -> forwarded", column(&Row::to_forward, worst));
    table.add("worst_in_controller", "slowest 1 %: forwarded -> verdict", column(&Row::in_controller, worst));
    table.add("worst_to_reply", "slowest 1 %: verdict -> reply", column(&Row::to_reply, worst));
    std::printf("  stages: %zu of %zu calm commands seen at every stage\n", rows.size(), sent.size());
  }
  // What the limit can admit: the burst and the rate over the span in which the bridge received
  // the flood's accepted commands, on its clock (most_admitted()). That span starts at the first
  // write at the earliest and ends before the bridge's last accepted reply to the flood (it may
  // still take a backlog of the flood's samples after the last write), +1 for rounding.
  double admit_span = 0.0;
  {
    std::lock_guard<std::mutex> l(replies.m);
    if (replies.flood_last_accepted > flood_start)
      admit_span = std::chrono::duration<double>(replies.flood_last_accepted - flood_start).count();
  }
  const double admissible = usar::bridge::most_admitted(profile.hmi.rate_limit, admit_span) + 1.0;
  const double p99 = table.row("calm").p99;
  const double windows = flood_wall / profile.hmi.rate_limit.refusal_report_s + 1.0;
  std::printf("flood: %zu waypoint commands in %.2f s (%.0f/s) from operator 'flood'\n", flood_sent.load(), flood_wall,
              static_cast<double>(flood_sent.load()) / flood_wall);
  std::printf("  flood replies: %zu accepted, %zu refused (%zu by the rate limit; at most %.0f allowed)\n",
              flood_accepted, flood_refused, flood_rate_limited, windows);
  if (profile.hmi.rate_limit.enabled)
    std::printf(
        "  the limit admits at most %.0f: burst %.0f + %.0f/s x %.2f s, from the first write to the last "
        "accepted reply (%.0f for the %.0f s written)\n",
        admissible, profile.hmi.rate_limit.burst, profile.hmi.rate_limit.commands_per_s, admit_span,
        usar::bridge::most_admitted(profile.hmi.rate_limit, seconds), seconds);
  if (!flood_reason.empty()) std::printf("  last rate-limit refusal: %s\n", flood_reason.c_str());
  if (!flood_other_reason.empty()) std::printf("  last other refusal: %s\n", flood_other_reason.c_str());
  std::printf("  calm operator: %zu waypoint commands at %.0f Hz, %zu answered, %zu refused, %zu unanswered\n",
              sent.size(), calm_hz, ms.size(), refused, unanswered);
  table.print();
  if (!refusal.empty()) std::printf("  last calm refusal: %s\n", refusal.c_str());
  std::printf("  bridge CPU: %.0f %% of one core\n", 100.0 * bridge_cpu / flood_wall);
  bench::print_result_line("flood", {{"flood_sent", flood_sent.load()},
                                     {"flood_s", flood_wall},
                                     {"flood_accepted", flood_accepted},
                                     {"flood_refused", flood_refused},
                                     {"flood_rate_limited", flood_rate_limited},
                                     {"rate_limit_windows", windows},
                                     {"flood_admit_span_s", admit_span},
                                     {"flood_admissible", profile.hmi.rate_limit.enabled ? admissible : -1.0},
                                     {"calm_sent", sent.size()},
                                     {"calm_refused", refused},
                                     {"calm_unanswered", unanswered},
                                     {"table", table.json()},
                                     {"bridge_cpu_percent", 100.0 * bridge_cpu / flood_wall}});
  bool ok = true;
  if (unanswered > 0 || rate_limited > 0) {
    std::fprintf(stderr, "FAIL: the calm operator was starved (%zu unanswered, %zu refused by the rate limit)\n",
                 unanswered, rate_limited);
    ok = false;
  }
  if (static_cast<double>(flood_rate_limited) > windows) {
    std::fprintf(stderr, "FAIL: %zu rate-limit refusals for %.0f report windows\n", flood_rate_limited, windows);
    ok = false;
  }
  if (profile.hmi.rate_limit.enabled && static_cast<double>(flood_accepted) > admissible) {
    std::fprintf(stderr, "FAIL: %zu flood commands accepted, the rate limit admits at most %.0f (in %.2f s)\n",
                 flood_accepted, admissible, admit_span);
    ok = false;
  }
  if (flood_rate_limited == 0) {
    std::fprintf(stderr, "FAIL: the flood was never refused by the rate limit\n");
    ok = false;
  }
  if (max_p99_ms > 0 && p99 > max_p99_ms) {
    std::fprintf(stderr, "FAIL: p99 %.1f ms exceeds %.1f ms\n", p99, max_p99_ms);
    ok = false;
  }
  return ok ? 0 : 1;
}
