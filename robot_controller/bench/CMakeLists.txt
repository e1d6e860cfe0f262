# One control tick with a 361-beam scan (goal: <= 20 us median), against
# baselines measured in the same run (docs/controller.md has the figures).
usar_benchmark(controller_tick_bench SOURCES tick_bench.cpp LINK controller_core bench_gbench)
