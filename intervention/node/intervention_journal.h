#pragma once

#include <memory>

#include "intervention/core/journal.h"
#include "system/profile/profile.h"

namespace usar::intervention {

/// The intervention service's alert journal for this run (intervention.journal_path), opened as
/// the folder's mission decides: a journal of another mission (another world, --new-mission) is
/// set aside and the service starts clean; records of robots that are not in this world are
/// dropped; a journal with something to drop is compacted first. `replay` gets what is restored.
/// Null (alerts not durable, logged) when the path is empty.
std::unique_ptr<FileJournal> open_journal(const Profile& p, JournalReplay& replay);

}  // namespace usar::intervention
