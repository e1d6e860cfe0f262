#include "hmi_bridge/node/journal_open.h"

#include "common/core/log.h"
#include "common/journal/mission.h"

namespace usar::bridge {

std::unique_ptr<BridgeJournal> open_bridge_journal(const Profile& profile, CommandGateway& gateway,
                                                   VictimRegistry& registry) {
  const BridgeConfig& cfg = profile.hmi;
  if (cfg.journal_path.empty()) {
    log::warn("hmi") << "hmi.journal_path is empty: the victim registry and interaction counts will not survive a restart";
    return nullptr;
  }
  const journal::Mission mission = journal::open_mission(journal::journal_folder(cfg.journal_path),
                                                         profile.world_identity(), journal::MissionStart::kAuto);
  journal::Replay raw = journal::read(cfg.journal_path, "the bridge journal");
  if (raw.exists && raw.mission != mission.id) {
    const std::string aside = journal::set_aside(cfg.journal_path, raw.mission);
    log::info("hmi") << "journal " << cfg.journal_path << " belongs to mission "
                     << raw.mission.value_or("(none: from before missions)") << ", not to " << mission.id
                     << " (this world): set aside as " << aside << ", starting clean";
    raw = journal::Replay{};
  }
  BridgeReplay replay = decode_bridge_journal(raw, cfg.journal_path);
  for (const std::string& line : drop_foreign_robots(replay.state, profile.robot_ids()))
    log::warn("hmi") << "journal " << cfg.journal_path << ": " << line;
  registry.restore(replay.state.victims);
  gateway.restore(replay.state.command_ids, replay.state.counts);
  if (raw.exists) {
    log::info("hmi") << "journal " << cfg.journal_path << " (mission " << mission.id << "): " << replay.records
                     << " record(s), " << replay.state.victims.size() << " victim(s), " << replay.state.counts.size()
                     << " operator(s)' counts, " << replay.state.command_ids.size() << " command id(s)"
                     << (replay.problems.empty() ? "" : ", " + std::to_string(replay.problems.size()) +
                                                            " damaged line(s) skipped");
    for (const std::string& p : replay.problems) log::warn("hmi") << "bridge journal: " << p;
  }
  auto j = std::make_unique<BridgeJournal>(cfg.journal_path, cfg.journal_sync, raw.last_seq + 1, raw.ends_mid_line,
                                           mission.id, cfg.journal_compact_kib, replay.state,
                                           gateway.tracker().admitted_total(),
                                           gateway.tracker().ledger().verdicts_total());
  if (!replay.problems.empty() || raw.ends_mid_line) {
    try {
      j->compact(gateway, registry);
    } catch (const std::exception& e) {
      log::error("hmi") << "bridge journal not compacted (appending to it as it is): " << e.what();
    }
  }
  return j;
}

}  // namespace usar::bridge
