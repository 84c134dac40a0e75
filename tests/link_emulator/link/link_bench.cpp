// Link model benchmarks.
//   BM_SubmitPoll: wall-clock cost of submit + poll per message on a LAN-like channel with
//     jitter, loss and duplication (the DDS emulator does this once per forwarded message).
//   BM_SimulatedThroughput/<bit/s>: offers twice the configured rate of 100-byte messages for
//     100 s of simulated time through a 16-message drop-newest queue and reports the wire
//     throughput achieved over the configured one (expected just under 1: the transmitter is
//     never idle) and the goodput (payload only).
#include "link_emulator/link/channel.h"

#include <benchmark/benchmark.h>

namespace teleprog::link {
namespace {

void BM_SubmitPoll(benchmark::State& state) {
  DirectionSpec spec;
  spec.delay_s = 0.0005;
  spec.bandwidth_bps = 100e6;
  spec.framing_overhead_bytes = 90;
  spec.jitter = {JitterSpec::Distribution::kUniform, 0.0001, false};
  spec.loss.probability = 0.01;
  spec.loss.burst = GilbertElliott{0.01, 0.25, 0.0, 0.5};
  spec.duplicate_probability = 0.001;
  LinkChannel channel(spec, 1);
  std::uint64_t id = 0;
  double t = 0;
  std::size_t events = 0;
  for (auto _ : state) {
    t += 0.001;
    channel.submit(id++, 200, t);
    events += channel.poll(t).size();
  }
  benchmark::DoNotOptimize(events);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_SubmitPoll);

void BM_SimulatedThroughput(benchmark::State& state) {
  const double rate_bps = static_cast<double>(state.range(0));
  const double duration_s = 100.0;
  const std::size_t payload = 100;
  DirectionSpec spec;
  spec.delay_s = 1.1;
  spec.bandwidth_bps = rate_bps;
  spec.framing_overhead_bytes = 16;
  spec.queue.limit_messages = 16;
  const double wire_bits = 8.0 * static_cast<double>(payload + spec.framing_overhead_bytes);
  const double offer_interval_s = 0.5 * wire_bits / rate_bps;  // offered at twice the rate
  double wire_ratio = 0, goodput_ratio = 0, offered = 0;
  for (auto _ : state) {
    LinkChannel channel(spec, 1);
    std::uint64_t id = 0;
    for (double t = 0; t < duration_s; t = static_cast<double>(id) * offer_interval_s) {
      channel.submit(id++, payload, t);
    }
    // Count messages whose transmission ended within [0, duration]: arrival - delay <= duration.
    std::uint64_t delivered = 0;
    for (const auto& e : channel.poll(duration_s + spec.delay_s)) {
      if (e.delivered && !e.duplicate) ++delivered;
    }
    const double configured_bits = rate_bps * duration_s;
    wire_ratio = static_cast<double>(delivered) * wire_bits / configured_bits;
    goodput_ratio = static_cast<double>(delivered) * 8.0 * payload / configured_bits;
    offered = static_cast<double>(id);
  }
  state.counters["achieved_over_configured"] = wire_ratio;
  state.counters["goodput_over_configured"] = goodput_ratio;
  state.counters["messages_offered"] = offered;
}
BENCHMARK(BM_SimulatedThroughput)->Arg(1200)->Arg(1000000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace teleprog::link

BENCHMARK_MAIN();
