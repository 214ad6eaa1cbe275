// Simulation benchmark (issue 5 "Measured"): MuJoCo steps per second of the default mine
// scenario (its real world: the collision proxies of the 120 m drift, three people, the lhd),
// recording, contact and distance bookkeeping included. The share of a `tofir run` frame spent
// in simulation comes from the run itself: `tofir run --json` prints sim_share.
//
//   ninja -C build tofir_sim_bench && build/bench/tofir_sim_bench --benchmark_format=json
#include <benchmark/benchmark.h>

#include <memory>

#include "core/paths.h"
#include "core/scenario.h"
#include "scenes/world/material.h"
#include "scenes/world/world_builder.h"
#include "sim/simulator.h"

namespace tofir {
namespace {

void BM_SimulatorStep(benchmark::State& state) {
  static const core::Scenario scenario = core::LoadScenarioFile(core::DefaultScenarioPath());
  static const scenes::World world =
      scenes::BuildWorld(scenario, scenes::MaterialLibrary::Default());
  auto sim = std::make_unique<sim::Simulator>(world, scenario);
  int64_t steps = 0;
  for (auto _ : state) {
    sim->Step();
    ++steps;
    // Start over before the run's end, so every step simulates the scenario's own time span.
    if (sim->time_s() >= scenario.duration_s) {
      state.PauseTiming();
      sim = std::make_unique<sim::Simulator>(world, scenario);
      state.ResumeTiming();
    }
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(
      static_cast<double>(steps) * sim->timestep_s(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimulatorStep)->Unit(benchmark::kMicrosecond)->MinTime(3.0);

}  // namespace
}  // namespace tofir

BENCHMARK_MAIN();
