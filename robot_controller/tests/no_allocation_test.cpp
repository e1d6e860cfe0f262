// The control tick does not allocate in steady state (thesis loop budget:
// 100 ms; a process hosting a thousand robots cannot afford the allocator in
// its loop). Every operator new in this binary is counted while a tick runs.
// The one exception is the maps growing: the first laser return (or searched
// cell) in a 64 x 64-cell tile of the occupancy grid (or of the searched map)
// allocates that tile (common/core/tiled_grid.h), so memory follows the area
// seen; such ticks are counted apart and may allocate only for their new tiles.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "robot_controller/core/controller.h"
#include "robot_controller/tests/toy_world.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace usar::controller {
namespace {

long allocations_during(RobotController& c, const Perception& p) {
  g_allocations = 0;
  g_counting = true;
  c.tick(p);
  g_counting = false;
  return g_allocations.load();
}

toy::World cluttered() {
  toy::World w(10.0, 8.0);
  for (const auto& b : {toy::Box{3.0, 2.0, 3.5, 2.5}, toy::Box{6.0, 5.0, 6.5, 5.5}, toy::Box{7.0, 1.5, 7.5, 2.0},
                        toy::Box{2.0, 5.5, 2.5, 6.0}})
    w.add_box(b);
  w.add_victim({{8.5, 6.5}, true, 1});
  w.add_victim({{1.5, 1.0}, false, 2});
  return w;
}

TEST(NoAllocation, SteadyStateTicksAllocateNothing) {
  for (Mode mode : {Mode::kAutonomous, Mode::kWeighted, Mode::kTeleoperated}) {
    const toy::World w = cluttered();
    ControllerConfig cfg;
    cfg.mediator.mode = mode;
    cfg.map.width_m = 10.0;
    cfg.map.height_m = 8.0;
    RobotController c("robot_1", cfg);
    toy::Plant plant;
    plant.pose = {5.0, 3.0, 0.4};
    Perception p;
    long total = 0, in_tile_ticks = 0;
    std::size_t new_tiles = 0, tile_ticks = 0;
    for (Tick k = 0; k < 2000; ++k) {
      w.perceive(plant.pose, k, p);
      if (mode != Mode::kAutonomous && k % 3 == 0) c.joystick({0.4, 0.3 * std::sin(0.01 * static_cast<double>(k)), false}, p.stamp);
      auto tile_count = [&c] { return c.map()->tile_count() + c.search_map()->tile_count(); };
      const std::size_t tiles = tile_count();
      const long n = allocations_during(c, p);
      const std::size_t added = tile_count() - tiles;
      if (k >= 300) {  // after warm-up: memories and buffers have their sizes
        if (added == 0) {
          total += n;
        } else {
          in_tile_ticks += n;
          new_tiles += added;
          ++tile_ticks;
        }
      }
      plant.step(c.last().command, 0.1);
    }
    EXPECT_EQ(total, 0) << mode_name(mode) << ": the tick allocated " << total << " times in "
                        << 1700 - tile_ticks << " steady-state ticks that reached no new map tile";
    // Per new tile: the tile itself and, now and then, the tile list and its slot list growing.
    EXPECT_LE(in_tile_ticks, static_cast<long>(3 * new_tiles)) << mode_name(mode) << ": " << tile_ticks << " ticks";
    EXPECT_LE(tile_ticks, 50u) << mode_name(mode) << ": the map keeps growing in steady state";
  }
}

TEST(NoAllocation, TheCounterWorks) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 2);
}

}  // namespace
}  // namespace usar::controller
