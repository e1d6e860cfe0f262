#include "intervention/core/journal.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>

#include "common/journal/journal.h"
#include "common/journal/mission.h"

namespace usar::intervention {

namespace {

using Json = journal::Json;

// Field readers: each returns false and names the field when it is missing or mistyped.
class Fields {
 public:
  Fields(const Json& obj, std::string prefix, std::string& error) : obj_(obj), prefix_(std::move(prefix)), error_(error) {}

  bool str(const char* key, std::string& out) {
    const Json* v = get(key);
    if (v == nullptr || !v->is_string()) return bad(key, "a string");
    out = v->get<std::string>();
    return true;
  }
  bool u64(const char* key, std::uint64_t& out) {
    const Json* v = get(key);
    if (v == nullptr || !v->is_number()) return bad(key, "a whole number");
    if (!v->is_number_unsigned()) return bad(key, "a whole number >= 0");
    out = v->get<std::uint64_t>();
    return true;
  }
  bool i64(const char* key, std::int64_t& out) {
    const Json* v = get(key);
    const bool fits = v != nullptr && (v->is_number_unsigned()
                                           ? v->get<std::uint64_t>() <= static_cast<std::uint64_t>(INT64_MAX)
                                           : v->is_number_integer());
    if (!fits) return bad(key, "a whole number");
    out = v->get<std::int64_t>();
    return true;
  }
  bool time(const char* key, SimTime& out) { return i64(key, out.ns); }

 private:
  const Json* get(const char* key) const {
    const auto it = obj_.find(key);
    return it == obj_.end() ? nullptr : &*it;
  }
  bool bad(const char* key, const char* what) {
    error_ = "field '" + prefix_ + key + "' is missing or not " + what;
    return false;
  }
  const Json& obj_;
  std::string prefix_;
  std::string& error_;
};

// A number, or null for a NaN (JSON has no NaN; the writer turns it into null).
bool parse_double(const Json& v, double& out) {
  if (v.is_null()) {
    out = std::nan("");
    return true;
  }
  if (!v.is_number()) return false;
  out = v.get<double>();
  return true;
}

template <class E>
bool parse_enum(const std::string& s, E& out, const std::vector<std::pair<const char*, E>>& names) {
  for (const auto& [n, e] : names)
    if (s == n) {
      out = e;
      return true;
    }
  return false;
}

bool decode_alert(const Json& a, Alert& out, std::string& error) {
  if (!a.is_object()) {
    error = "field 'alert' is not an object";
    return false;
  }
  Fields f(a, "alert.", error);
  std::string severity, state;
  std::uint64_t tick = 0, escalations = 0;
  if (!f.u64("id", out.id) || !f.str("robot", out.robot_id) || !f.str("recogniser", out.recogniser) ||
      !f.str("kind", out.kind) || !f.str("severity", severity) || !f.str("state", state) ||
      !f.str("message", out.message) || !f.u64("raised_tick", tick) || !f.time("raised_at_ns", out.raised_at) ||
      !f.time("acknowledged_at_ns", out.acknowledged_at) || !f.str("acknowledged_by", out.acknowledged_by) ||
      !f.time("resolved_at_ns", out.resolved_at) || !f.str("resolved_by", out.resolved_by) ||
      !f.u64("escalations", escalations))
    return false;
  out.raised_tick = tick;
  out.escalations = static_cast<std::uint32_t>(escalations);
  if (out.id == 0) {
    error = "alert id 0 is not a valid id";
    return false;
  }
  if (!parse_enum<Severity>(severity, out.severity,
                            {{"info", Severity::kInfo}, {"warning", Severity::kWarning}, {"critical", Severity::kCritical}})) {
    error = "unknown severity '" + severity + "'";
    return false;
  }
  if (!parse_enum<AlertState>(state, out.state,
                              {{"raised", AlertState::kRaised},
                               {"acknowledged", AlertState::kAcknowledged},
                               {"resolved", AlertState::kResolved}})) {
    error = "unknown alert state '" + state + "'";
    return false;
  }
  const auto ev = a.find("evidence");
  if (ev == a.end() || !ev->is_array()) {
    error = "field 'alert.evidence' is missing or not a list";
    return false;
  }
  for (const Json& item : *ev) {
    Evidence e;
    if (!item.is_array() || item.size() != 2 || !item[0].is_string() || !parse_double(item[1], e.value)) {
      error = "field 'alert.evidence' holds an entry that is not [name, number]";
      return false;
    }
    e.name = item[0].get<std::string>();
    out.evidence.push_back(std::move(e));
  }
  const auto by = a.find("escalated_by");
  if (by != a.end()) {
    if (!by->is_array()) {
      error = "field 'alert.escalated_by' is not a list";
      return false;
    }
    for (const Json& item : *by) {
      if (!item.is_string()) {
        error = "field 'alert.escalated_by' holds a non-string";
        return false;
      }
      out.escalated_by.push_back(item.get<std::string>());
    }
  }
  return true;
}

}  // namespace

namespace {

constexpr const char* kWhat = "the alert journal";

// The record of one event, without its sequence number (the journal sets it).
Json event_json(const AlertEvent& e) {
  const Alert& a = e.alert;
  Json evidence = Json::array();
  for (const Evidence& x : a.evidence) evidence.push_back(Json::array({x.name, x.value}));  // NaN, Inf: null
  const Json alert = {{"id", a.id},
                      {"robot", a.robot_id},
                      {"recogniser", a.recogniser},
                      {"kind", a.kind},
                      {"severity", severity_name(a.severity)},
                      {"state", alert_state_name(a.state)},
                      {"message", a.message},
                      {"evidence", std::move(evidence)},
                      {"raised_tick", a.raised_tick},
                      {"raised_at_ns", a.raised_at.ns},
                      {"acknowledged_at_ns", a.acknowledged_at.ns},
                      {"acknowledged_by", a.acknowledged_by},
                      {"resolved_at_ns", a.resolved_at.ns},
                      {"resolved_by", a.resolved_by},
                      {"escalations", a.escalations},
                      {"escalated_by", a.escalated_by}};
  return Json{{"v", 1},     {"seq", 0},       {"event", alert_event_name(e.kind)}, {"at_ns", e.at.ns},
              {"by", e.by}, {"note", e.note}, {"alert", alert}};
}

// An event record's fields (after the shared framing checked checksum, JSON and seq).
bool decode_event(const Json& root, JournalRecord& r, std::string& error) {
  Fields f(root, "", error);
  std::uint64_t version = 0;
  std::string event;
  if (!f.u64("v", version) || !f.u64("seq", r.seq) || !f.str("event", event) || !f.time("at_ns", r.event.at) ||
      !f.str("by", r.event.by) || !f.str("note", r.event.note))
    return false;
  if (version != 1) {
    error = "record version " + std::to_string(version) + " is not supported (this build reads version 1)";
    return false;
  }
  if (!parse_enum<AlertEventKind>(event, r.event.kind,
                                  {{"raised", AlertEventKind::kRaised},
                                   {"acknowledged", AlertEventKind::kAcknowledged},
                                   {"resolved", AlertEventKind::kResolved},
                                   {"escalated", AlertEventKind::kEscalated}})) {
    error = "unknown event '" + event + "'";
    return false;
  }
  const auto alert = root.find("alert");
  if (alert == root.end()) {
    error = "field 'alert' is missing";
    return false;
  }
  return decode_alert(*alert, r.event.alert, error);
}

// The event a compacted journal records for an alert in its present state.
AlertEvent state_event(const Alert& a) {
  AlertEvent e;
  e.kind = !a.open() ? AlertEventKind::kResolved
           : a.state == AlertState::kAcknowledged ? AlertEventKind::kAcknowledged
                                                  : AlertEventKind::kRaised;
  e.at = !a.open() ? a.resolved_at : a.state == AlertState::kAcknowledged ? a.acknowledged_at : a.raised_at;
  e.by = "compaction";
  e.alert = a;
  return e;
}

}  // namespace

std::string encode_record(const JournalRecord& r) {
  Json j = event_json(r.event);
  j["seq"] = r.seq;
  return journal::frame(j);
}

DecodedRecord decode_record(std::string_view line) {
  DecodedRecord out;
  journal::Unframed u = journal::unframe(line);
  if (!u.record) {
    out.error = u.error;
    return out;
  }
  JournalRecord r;
  if (!decode_event(*u.record, r, out.error)) return out;
  out.record = std::move(r);
  return out;
}

JournalReplay read_journal(const std::string& path) {
  journal::Replay raw = journal::read(path, kWhat);
  JournalReplay out;
  out.exists = raw.exists;
  out.last_seq = raw.last_seq;
  out.ends_mid_line = raw.ends_mid_line;
  out.mission = raw.mission;
  out.bytes = raw.bytes;
  out.problems = std::move(raw.problems);
  std::map<std::uint64_t, std::pair<std::uint64_t, Alert>> newest;  // id -> (seq, alert)
  for (const journal::Entry& e : raw.entries) {
    if (journal::mission_of(e.record)) continue;  // the mission header
    JournalRecord r;
    std::string error;
    if (!decode_event(e.record, r, error)) {
      out.problems.push_back(path + ":" + std::to_string(e.line) + ": " + error + "; skipped");
      continue;
    }
    ++out.records;
    const Alert& a = r.event.alert;
    out.max_alert_id = std::max(out.max_alert_id, a.id);
    auto it = newest.find(a.id);
    if (it == newest.end() || it->second.first <= r.seq) newest[a.id] = {r.seq, a};
  }
  std::stable_sort(out.problems.begin(), out.problems.end(), [](const std::string& x, const std::string& y) {
    auto line_of = [](const std::string& s) {
      const auto end = s.find(": ");
      const auto colon = s.rfind(':', end == std::string::npos ? s.size() : end - 1);
      return colon == std::string::npos ? 0ull : std::strtoull(s.c_str() + colon + 1, nullptr, 10);
    };
    return line_of(x) < line_of(y);
  });
  for (auto& [id, entry] : newest) out.alerts.push_back(std::move(entry.second));
  return out;
}

std::vector<std::string> drop_foreign_robots(JournalReplay& replay, const std::vector<std::string>& robots) {
  return journal::drop_foreign_robots(replay.alerts, robots, [](const Alert& a) -> const std::string& { return a.robot_id; },
                                      "alert(s)");
}

std::vector<Alert> journal_keep_set(const std::vector<Alert>& alerts, int resolved_history) {
  std::set<std::uint64_t> keep;
  std::vector<const Alert*> resolved;
  std::map<std::pair<std::string, std::string>, const Alert*> newest_of_track;
  for (const Alert& a : alerts) {
    if (a.open())
      keep.insert(a.id);
    else
      resolved.push_back(&a);
    const Alert*& n = newest_of_track[{a.robot_id, a.recogniser}];
    if (n == nullptr || n->id < a.id) n = &a;
  }
  std::sort(resolved.begin(), resolved.end(), [](const Alert* x, const Alert* y) { return x->id > y->id; });
  for (std::size_t i = 0; i < resolved.size() && i < static_cast<std::size_t>(std::max(0, resolved_history)); ++i)
    keep.insert(resolved[i]->id);
  // The highest id is the newest alert of its own track, so it is kept here too.
  for (const auto& [track, a] : newest_of_track) keep.insert(a->id);
  std::vector<Alert> out;
  for (const Alert& a : alerts)
    if (keep.count(a.id) != 0) out.push_back(a);
  std::sort(out.begin(), out.end(), [](const Alert& x, const Alert& y) { return x.id < y.id; });
  return out;
}

std::vector<Alert> journal_keep_set(const JournalReplay& replay, int resolved_history) {
  return journal_keep_set(replay.alerts, resolved_history);
}

std::uint64_t compact_journal(const std::string& path, const std::vector<Alert>& keep, std::uint64_t first_seq,
                              const std::string& mission) {
  std::string bytes;
  std::uint64_t seq = first_seq;
  if (!mission.empty()) bytes += journal::frame(Json{{"v", 1}, {"seq", seq++}, {"mission", mission}});
  for (const Alert& a : keep) bytes += encode_record({seq++, state_event(a)});
  journal::replace_atomically(path, bytes, true, kWhat);
  return seq;
}

FileJournal::FileJournal(const std::string& path, bool sync, std::uint64_t next_seq, bool ends_mid_line,
                         const std::string& mission)
    : file_(path, kWhat, sync, next_seq, ends_mid_line, mission) {}

void FileJournal::append(const AlertEvent& e) { file_.append(event_json(e)); }

void FileJournal::compact(const std::vector<Alert>& keep) {
  std::vector<Json> records;
  records.reserve(keep.size());
  for (const Alert& a : keep) records.push_back(event_json(state_event(a)));
  file_.compact(std::move(records));
}

}  // namespace usar::intervention
