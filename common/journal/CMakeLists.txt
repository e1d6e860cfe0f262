# usar_journal: the append-only journal every durable service shares (records
# with sequence numbers, crash-safe replay, atomic compaction) and missions
# (which world a journal belongs to). Plain C++ and nlohmann_json.
usar_core_library(usar_journal
  SOURCES journal.cpp mission.cpp background_replacer.cpp
  DEPENDS nlohmann_json::nlohmann_json)
