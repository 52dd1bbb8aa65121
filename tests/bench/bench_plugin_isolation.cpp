// What process isolation costs per footfall: the null plugin called in-process and through
// its child process (one request and one reply over a socketpair), with a stride of
// samples. Footfalls come at 1-2 Hz, so the difference is the overhead per second of walk.
#include <benchmark/benchmark.h>

#include <vector>

#include "pdrnav/aiding/heading_aid_loader.hpp"
#include "pdrnav/config/config_node.hpp"

namespace {

using namespace pdrnav;

std::unique_ptr<HeadingAid> null_aid(const char* isolation) {
  const ConfigNode root = ConfigNode::parse(
      std::string("aiding:\n  instances:\n    n:\n      type: \"null\"\n      isolation: ") + isolation + "\n", "bench");
  std::vector<std::string> warnings;
  auto aids = load_heading_aids(root.child("aiding"), "", {}, warnings);
  return std::move(aids.at(0));
}

void footfalls(benchmark::State& state, const char* isolation) {
  auto aid = null_aid(isolation);
  const std::vector<NavigatedSample> samples(static_cast<std::size_t>(state.range(0)));
  Footfall f;
  for (auto _ : state) {
    ++f.index;
    benchmark::DoNotOptimize(aid->on_footfall(f, samples, 0.0, 0.01, false, {}));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_FootfallInProcess(benchmark::State& state) { footfalls(state, "in-process"); }
void BM_FootfallIsolated(benchmark::State& state) { footfalls(state, "process"); }
// 0 samples, a 1-s stride at 100 Hz and at 1 kHz.
BENCHMARK(BM_FootfallInProcess)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FootfallIsolated)->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {
// Start-up and teardown: load + create + destroy (isolated: fork, dlopen in the child, reap).
void BM_CreateDestroy(benchmark::State& state, const char* isolation) {
  for (auto _ : state) benchmark::DoNotOptimize(null_aid(isolation));
}
void BM_CreateDestroyInProcess(benchmark::State& state) { BM_CreateDestroy(state, "in-process"); }
void BM_CreateDestroyIsolated(benchmark::State& state) { BM_CreateDestroy(state, "process"); }
BENCHMARK(BM_CreateDestroyInProcess)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CreateDestroyIsolated)->Unit(benchmark::kMillisecond);
}  // namespace
