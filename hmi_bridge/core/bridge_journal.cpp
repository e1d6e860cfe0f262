#include "hmi_bridge/core/bridge_journal.h"

#include <algorithm>
#include <stdexcept>

#include "common/journal/mission.h"

namespace usar::bridge {

namespace {

using journal::Json;

constexpr const char* kWhat = "the bridge journal";
constexpr std::size_t kIdsPerRecord = 500;  ///< command ids per compacted record

Json victim_json(const VictimRecord& r) {
  return Json{{"v", 1},
              {"seq", 0},
              {"kind", "victim"},
              {"id", r.id},
              {"x", r.position.x()},
              {"y", r.position.y()},
              {"label", victim_label_name(r.label)},
              {"label_source", r.label_source},
              {"labelled_by", r.labelled_by},
              {"first_seen_by", r.first_seen_by},
              {"first_seen_ns", r.first_seen.ns},
              {"labelled_at_ns", r.labelled_at.ns},
              {"sightings", r.sightings},
              {"revision", r.revision}};
}

Json counts_json(const InteractionCounter::Snapshot& s) {
  Json entries = Json::array();
  for (const auto& e : s.entries) entries.push_back(Json::array({e.robot_id, e.kind, e.count}));
  return Json{{"v", 1}, {"seq", 0}, {"kind", "counts"}, {"operator", s.operator_id}, {"rejected", s.rejected},
              {"entries", std::move(entries)}};
}

using KeyIt = std::deque<CommandLedger::Key>::const_iterator;

const CommandLedger::Key* key_of(const CommandLedger::Key& k) { return &k; }
const CommandLedger::Key* key_of(const CommandLedger::Key* k) { return k; }  // the answer log's (nullptr: forgotten)

// Admitted ids as appended (`answered_flag` false) or compacted (answered ids whose verdict is gone marked 1).
Json ids_json(const CommandLedger& ledger, KeyIt from, KeyIt to, bool answered_flag) {
  Json ids = Json::array();
  for (auto it = from; it != to; ++it) {
    const auto e = ledger.find(*it);
    Json id = Json::array({it->first, it->second, e ? e->digest : std::string()});
    if (answered_flag && e && e->answered && !e->verdict) id.push_back(1);
    ids.push_back(std::move(id));
  }
  return Json{{"v", 1}, {"seq", 0}, {"kind", "commands"}, {"digests", kCommandDigestVersion}, {"ids", std::move(ids)}};
}

// The verdicts of the ids in [from, to) (the window's or the answer log's) that are answered
// (`only_kept`: those whose verdict is kept).
template <class It>
Json verdicts_json(const CommandLedger& ledger, It from, It to, bool only_kept) {
  Json replies = Json::array();
  for (auto it = from; it != to; ++it) {
    const CommandLedger::Key* k = key_of(*it);
    if (k == nullptr) continue;
    const auto e = ledger.find(*k);
    if (!e || !e->answered || (only_kept && !e->verdict)) continue;
    if (!e->verdict) {
      replies.push_back(Json::array({k->first, k->second}));
      continue;
    }
    const Reply& r = *e->verdict;
    replies.push_back(Json::array({k->first, k->second, r.accepted, r.command_kind, r.robot_id, r.reason, r.detail}));
  }
  return Json{{"v", 1}, {"seq", 0}, {"kind", "verdicts"}, {"replies", std::move(replies)}};
}

// The ids (oldest first) and the verdicts (merged into the newest record of their id). Digests
// of another version than this build's (records without "digests": version 1) restore as
// unknown: the id is still known, a re-send of it a replay.
void decode_commands(const Json& j, std::vector<CommandLedger::Entry>& entries,
                     std::map<CommandLedger::Key, std::size_t>& index) {
  const bool digests_current = j.value("digests", 1) == kCommandDigestVersion;
  for (const Json& id : j.at("ids")) {
    CommandLedger::Entry e;
    e.operator_id = id.at(0).get<std::string>();
    e.command_id = id.at(1).get<std::string>();
    if (id.size() > 2 && digests_current) e.digest = id.at(2).get<std::string>();
    e.answered = id.size() > 3 && id.at(3).get<int>() == 1;
    index[{e.operator_id, e.command_id}] = entries.size();
    entries.push_back(std::move(e));
  }
}

void decode_verdicts(const Json& j, std::vector<CommandLedger::Entry>& entries,
                     const std::map<CommandLedger::Key, std::size_t>& index) {
  for (const Json& v : j.at("replies")) {
    auto it = index.find({v.at(0).get<std::string>(), v.at(1).get<std::string>()});
    if (it == index.end()) continue;  // an id the window had already forgotten
    CommandLedger::Entry& e = entries[it->second];
    e.answered = true;
    if (v.size() < 7) continue;
    Reply r;
    r.operator_id = e.operator_id;
    r.command_id = e.command_id;
    r.accepted = v.at(2).get<bool>();
    r.command_kind = v.at(3).get<std::string>();
    r.robot_id = v.at(4).get<std::string>();
    r.reason = v.at(5).get<std::string>();
    r.detail = v.at(6).get<std::string>();
    e.verdict = std::move(r);
  }
}

// Each reader names the member it missed; all throw Json's type_error on a wrong type.
bool decode_victim(const Json& j, VictimRecord& r, std::string& error) {
  const std::string label = j.at("label").get<std::string>();
  if (label == "real") r.label = VictimLabel::kReal;
  else if (label == "negative") r.label = VictimLabel::kNegative;
  else if (label == "unknown") r.label = VictimLabel::kUnknown;
  else {
    error = "unknown victim label '" + label + "' (allowed: real, negative, unknown)";
    return false;
  }
  r.id = j.at("id").get<std::uint32_t>();
  r.position = Vec2(j.at("x").get<double>(), j.at("y").get<double>());
  r.label_source = j.at("label_source").get<std::string>();
  r.labelled_by = j.at("labelled_by").get<std::string>();
  r.first_seen_by = j.at("first_seen_by").get<std::string>();
  r.first_seen = SimTime{j.at("first_seen_ns").get<std::int64_t>()};
  r.labelled_at = SimTime{j.at("labelled_at_ns").get<std::int64_t>()};
  r.sightings = j.at("sightings").get<std::uint32_t>();
  // Journals written before records had revisions: 0 (the registry's count starts above them).
  r.revision = j.contains("revision") ? j.at("revision").get<std::uint64_t>() : 0;
  if (r.id == 0) {
    error = "victim id 0 is not a valid id";
    return false;
  }
  return true;
}

InteractionCounter::Snapshot decode_counts(const Json& j) {
  InteractionCounter::Snapshot s;
  s.operator_id = j.at("operator").get<std::string>();
  s.rejected = j.at("rejected").get<std::uint64_t>();
  for (const Json& e : j.at("entries")) {
    InteractionCounter::Entry x{e.at(0).get<std::string>(), e.at(1).get<std::string>(), e.at(2).get<std::uint64_t>()};
    s.total += x.count;
    s.entries.push_back(std::move(x));
  }
  return s;
}

}  // namespace

const char* victim_label_name(VictimLabel l) {
  switch (l) {
    case VictimLabel::kReal: return "real";
    case VictimLabel::kNegative: return "negative";
    case VictimLabel::kUnknown: return "unknown";
  }
  return "unknown";
}

BridgeReplay decode_bridge_journal(const journal::Replay& raw, const std::string& path) {
  BridgeReplay out;
  out.problems = raw.problems;
  std::map<std::uint32_t, VictimRecord> victims;
  std::map<std::string, InteractionCounter::Snapshot> counts;
  std::map<CommandLedger::Key, std::size_t> id_index;
  for (const journal::Entry& e : raw.entries) {
    if (journal::mission_of(e.record)) continue;
    const std::string where = path + ":" + std::to_string(e.line) + ": ";
    std::string error;
    try {
      const auto v = e.record.find("v");
      if (v == e.record.end() || !v->is_number_unsigned() || v->get<std::uint64_t>() != 1) {
        out.problems.push_back(where + "record version is missing or not 1 (this build reads version 1); skipped");
        continue;
      }
      const std::string kind = e.record.at("kind").get<std::string>();
      if (kind == "victim") {
        VictimRecord r;
        if (!decode_victim(e.record, r, error)) {
          out.problems.push_back(where + error + "; skipped");
          continue;
        }
        victims[r.id] = r;
      } else if (kind == "counts") {
        InteractionCounter::Snapshot s = decode_counts(e.record);
        counts[s.operator_id] = std::move(s);
      } else if (kind == "commands") {
        decode_commands(e.record, out.state.command_ids, id_index);
      } else if (kind == "verdicts") {
        decode_verdicts(e.record, out.state.command_ids, id_index);
      } else {
        out.problems.push_back(where + "unknown record kind '" + kind +
                               "' (allowed: victim, counts, commands, verdicts); skipped");
        continue;
      }
      ++out.records;
    } catch (const Json::exception& x) {
      out.problems.push_back(where + "a field is missing or of the wrong type (" + x.what() + "); skipped");
    }
  }
  for (auto& [id, r] : victims) out.state.victims.push_back(std::move(r));
  for (auto& [op, s] : counts) out.state.counts.push_back(std::move(s));
  return out;
}

std::vector<std::string> drop_foreign_robots(BridgeState& state, const std::vector<std::string>& robots) {
  return journal::drop_foreign_robots(
      state.victims, robots, [](const VictimRecord& r) -> const std::string& { return r.first_seen_by; },
      "victim(s) (first seen by it)");
}

BridgeJournal::BridgeJournal(const std::string& path, bool sync, std::uint64_t next_seq, bool ends_mid_line,
                             const std::string& mission, int compact_kib, const BridgeState& restored,
                             std::uint64_t restored_ids_total, std::uint64_t restored_verdicts_total)
    : file_(path, kWhat, sync, next_seq, ends_mid_line, mission),
      compact_at_(static_cast<std::uint64_t>(std::max(4, compact_kib)) * 1024u),
      threshold_(compact_at_),
      ids_journaled_(restored_ids_total),
      verdicts_journaled_(restored_verdicts_total) {
  for (const VictimRecord& r : restored.victims)
    victims_[r.id] = VictimKey{r.label, r.label_source, r.labelled_by, r.labelled_at.ns, r.revision};
  for (const auto& s : restored.counts) counts_[s.operator_id] = CountsKey{s.total, s.rejected, s.entries.size()};
}

std::size_t BridgeJournal::record(const CommandGateway& gateway, const VictimRegistry& registry) {
  std::vector<Json> out;
  std::vector<std::pair<std::uint32_t, VictimKey>> victims;
  for (const auto& [id, r] : registry.records()) {
    VictimKey k{r.label, r.label_source, r.labelled_by, r.labelled_at.ns, r.revision};
    auto it = victims_.find(id);
    if (it != victims_.end() && it->second == k) continue;
    out.push_back(victim_json(r));
    victims.emplace_back(id, std::move(k));
  }
  std::vector<std::pair<std::string, CountsKey>> counts;
  for (const auto& s : gateway.counter().snapshot()) {
    CountsKey k{s.total, s.rejected, s.entries.size()};
    auto it = counts_.find(s.operator_id);
    if (it != counts_.end() && it->second == k) continue;
    out.push_back(counts_json(s));
    counts.emplace_back(s.operator_id, k);
  }
  const CommandLedger& t = gateway.tracker().ledger();
  const std::uint64_t fresh = std::min<std::uint64_t>(t.admitted_total() - ids_journaled_, t.window().size());
  if (fresh > 0)
    out.push_back(ids_json(t, t.window().end() - static_cast<std::ptrdiff_t>(fresh), t.window().end(), false));
  const std::uint64_t answered =
      std::min<std::uint64_t>(t.verdicts_total() - verdicts_journaled_, t.answer_log().size());
  if (answered > 0)
    out.push_back(verdicts_json(t, t.answer_log().end() - static_cast<std::ptrdiff_t>(answered), t.answer_log().end(),
                                false));
  if (out.empty()) return 0;
  const std::size_t n = out.size();
  file_.append_all(std::move(out));  // durable before anything it covers goes out
  for (auto& [id, k] : victims) victims_[id] = std::move(k);
  for (auto& [op, k] : counts) counts_[op] = k;
  ids_journaled_ = t.admitted_total();
  verdicts_journaled_ = t.verdicts_total();
  if (file_.bytes() > compact_at_) compact(gateway, registry);
  return n;
}

void BridgeJournal::compact(const CommandGateway& gateway, const VictimRegistry& registry) {
  std::vector<Json> all;
  for (const auto& [id, r] : registry.records()) all.push_back(victim_json(r));
  for (const auto& s : gateway.counter().snapshot()) all.push_back(counts_json(s));
  const CommandLedger& ledger = gateway.tracker().ledger();
  const auto& w = ledger.window();
  const auto chunk = [&](std::size_t i) { return w.begin() + static_cast<std::ptrdiff_t>(std::min(w.size(), i)); };
  for (std::size_t i = 0; i < w.size(); i += kIdsPerRecord)
    all.push_back(ids_json(ledger, chunk(i), chunk(i + kIdsPerRecord), true));
  for (std::size_t i = 0; i < w.size(); i += kIdsPerRecord) {
    Json v = verdicts_json(ledger, chunk(i), chunk(i + kIdsPerRecord), true);
    if (!v.at("replies").empty()) all.push_back(std::move(v));
  }
  file_.compact(std::move(all));
  ++compactions_;
  // What must be kept may itself be large: compact again only once the file doubled past it.
  compact_at_ = std::max(threshold_, 2 * file_.bytes());
}

}  // namespace usar::bridge
