// What the command-id window costs per remembered id (docs/operator-api.md "Command ids": the
// newest 20,000 ids, each operator's newest 1,000 answered keeping their verdict), measured as the
// heap the ledger holds (glibc's mallinfo2: bytes in use, allocator overhead included) once full
// of answered waypoint commands of one operator, as a soak's scripted operator sends them.
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hmi_bridge/core/command_ledger.h"

namespace usar::bridge {
namespace {

std::size_t heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

struct Footprint {
  double bytes_per_id = 0;
  std::size_t ids = 0, verdicts = 0;
};

Footprint fill(std::size_t max_ids, const std::string& id_prefix) {
  // The commands and their replies are made before the measurement: only what the ledger keeps counts.
  std::vector<CommandHeader> headers;
  std::vector<std::string> digests;
  std::vector<Reply> replies;
  for (std::size_t i = 0; i < max_ids; ++i) {
    const WaypointCommand w{{id_prefix + std::to_string(i), "operator_1", "robot_" + std::to_string(1 + i % 50)},
                            WaypointAction::kAdd, {Vec2(1.0 + static_cast<double>(i % 17), 2.0)}, 0.5};
    headers.push_back(w.h);
    digests.push_back(command_digest(w));
    replies.push_back(i % 10 == 9 ? reject(w, "robot_1 did not answer within 1 s; the command may not have been applied")
                                  : accept(w));
  }
  const std::size_t before = heap_in_use();
  auto ledger = std::make_unique<CommandLedger>(max_ids, 1000);
  for (std::size_t i = 0; i < max_ids; ++i) {
    ledger->admit(headers[i], digests[i]);
    ledger->answer(replies[i]);
  }
  const std::size_t after = heap_in_use();
  Footprint f;
  f.ids = ledger->window().size();
  f.verdicts = ledger->verdicts_kept();
  f.bytes_per_id = static_cast<double>(after - before) / static_cast<double>(f.ids);
  return f;
}

TEST(CommandLedgerMemory, AFullWindowCostsAtMostTheBoundPerId) {
  const Footprint short_ids = fill(20000, "soak-");
  const Footprint uuids = fill(20000, "8c7e0f52-3a41-4d7b-9f0e-");  // 36-character ids, as UUIDs
  std::printf("command-id window: %.0f B per id (ids like soak-123), %.0f B per id (36-character ids); "
              "%zu ids, %zu verdicts kept\n",
              short_ids.bytes_per_id, uuids.bytes_per_id, short_ids.ids, short_ids.verdicts);
  ASSERT_EQ(short_ids.ids, 20000u);
  ASSERT_EQ(short_ids.verdicts, 1000u);
  EXPECT_LE(short_ids.bytes_per_id, 300.0);
  EXPECT_LE(uuids.bytes_per_id, 400.0);
}

// A digest of command_digest()'s form is kept as its 64 bits, any other as is: either way a
// re-send is the same command exactly when the digest strings are equal, and the journal gets
// back the string it was given.
TEST(CommandLedgerMemory, DigestsAreComparedExactlyHoweverTheyAreKept) {
  using Seen = CommandLedger::Seen;
  CommandLedger l(100, 10);
  const std::vector<std::string> digests = {"0123456789abcdef", "0123456789ABCDEF", "0123456789abcde", "0123456789abcdefg",
                                            "00000000000000000", "0000000000000000", "ffffffffffffffff", "d",
                                            std::string("0123456789abcde\0", 16)};
  for (std::size_t i = 0; i < digests.size(); ++i) {
    const CommandHeader h{"id-" + std::to_string(i), "op", "robot_1"};
    ASSERT_EQ(l.admit(h, digests[i]).seen, Seen::kNew);
    ASSERT_EQ(l.find({"op", h.command_id})->digest, digests[i]) << i;
    for (std::size_t j = 0; j < digests.size(); ++j)
      EXPECT_EQ(l.admit(h, digests[j]).seen, i == j ? Seen::kPending : Seen::kOtherCommand) << i << " vs " << j;
  }
  ASSERT_EQ(l.admit({"unknown", "op", "robot_1"}, "").seen, Seen::kNew);
  EXPECT_EQ(l.find({"op", "unknown"})->digest, "");
  EXPECT_EQ(l.admit({"unknown", "op", "robot_1"}, "0123456789abcdef").seen, Seen::kPending)
      << "an unknown digest (a journal from before digests): a re-send is the same command whatever it is";
}

}  // namespace
}  // namespace usar::bridge
