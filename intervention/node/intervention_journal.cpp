#include "intervention/node/intervention_journal.h"

#include <exception>
#include <string>
#include <vector>

#include "common/core/log.h"
#include "common/journal/mission.h"

namespace usar::intervention {

std::unique_ptr<FileJournal> open_journal(const Profile& p, JournalReplay& replay) {
  const InterventionConfig& cfg = p.intervention;
  if (cfg.journal_path.empty()) {
    log::warn("intervention") << "intervention.journal_path is empty: alerts will not survive a restart";
    return nullptr;
  }
  // The journal belongs to the folder's mission (the launcher decides it; alone, the same world continues it).
  const journal::Mission mission =
      journal::open_mission(journal::journal_folder(cfg.journal_path), p.world_identity(), journal::MissionStart::kAuto);
  replay = read_journal(cfg.journal_path);
  if (replay.exists && replay.mission != mission.id) {
    const std::string aside = journal::set_aside(cfg.journal_path, replay.mission);
    log::info("intervention") << "journal " << cfg.journal_path << " belongs to mission "
                              << replay.mission.value_or("(none: from before missions)") << ", not to " << mission.id
                              << " (this world): set aside as " << aside << ", starting clean";
    replay = JournalReplay{};
  }
  for (const std::string& line : drop_foreign_robots(replay, p.robot_ids()))
    log::warn("intervention") << "journal " << cfg.journal_path << ": " << line;
  if (replay.exists) {
    std::size_t open = 0;
    for (const auto& a : replay.alerts) open += a.open() ? 1 : 0;
    log::info("intervention") << "journal " << cfg.journal_path << " (mission " << mission.id << "): " << replay.records
                              << " record(s), " << replay.alerts.size() << " alert(s), " << open << " open"
                              << (replay.problems.empty() ? "" : ", " + std::to_string(replay.problems.size()) +
                                                                     " damaged line(s) skipped");
  }
  std::uint64_t next_seq = replay.last_seq + 1;
  bool torn = replay.ends_mid_line;
  // Compacted at every start that has something to drop (superseded records, alerts past the
  // resolved history, damaged lines), so restarts do not let the journal grow without end;
  // while running, the service compacts it past intervention.journal_max_bytes.
  const std::vector<Alert> keep = journal_keep_set(replay, cfg.resolved_history);
  if (replay.exists && (replay.records > keep.size() || !replay.problems.empty() || torn)) {
    try {
      next_seq = compact_journal(cfg.journal_path, keep, next_seq, mission.id);
      torn = false;
      log::info("intervention") << "journal compacted: " << replay.records << " record(s) -> " << keep.size()
                                << " (the previous file is " << cfg.journal_path << ".1)";
    } catch (const std::exception& e) {
      log::error("intervention") << "journal not compacted (appending to it as it is): " << e.what();
    }
  }
  return std::make_unique<FileJournal>(cfg.journal_path, cfg.journal_sync, next_seq, torn, mission.id);
}

}  // namespace usar::intervention
