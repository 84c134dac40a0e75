#include "link_emulator/link/channel.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace teleprog::link {
namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.283185307179586476925286766559;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

LinkChannel::LinkChannel(DirectionSpec spec, std::uint64_t seed)
    : spec_(std::move(spec)),
      rng_(seed),
      tx_free_s_(kNever),
      last_arrival_s_(kNever),
      last_time_s_(kNever) {
  validate(spec_);
}

double LinkChannel::serialisation_time_s(std::size_t payload_bytes) const {
  if (spec_.bandwidth_bps <= 0) return 0.0;
  const double bits = 8.0 * static_cast<double>(payload_bytes + spec_.framing_overhead_bytes);
  return bits / spec_.bandwidth_bps;
}

void LinkChannel::check_time(double now_s) {
  if (!std::isfinite(now_s)) {
    throw std::invalid_argument("LinkChannel: time is not finite: " + std::to_string(now_s));
  }
  if (now_s < last_time_s_) {
    throw std::invalid_argument("LinkChannel: time went backwards: " + std::to_string(now_s) +
                                " s after " + std::to_string(last_time_s_) + " s");
  }
  last_time_s_ = now_s;
}

double LinkChannel::uniform01() {
  // 53 random bits -> [0, 1). Our own mapping rather than std::uniform_real_distribution so the
  // stream is identical with every standard library.
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

double LinkChannel::draw_jitter_s() {
  const JitterSpec& j = spec_.jitter;
  switch (j.distribution) {
    case JitterSpec::Distribution::kNone:
      return 0.0;
    case JitterSpec::Distribution::kUniform:
      return j.scale_s * uniform01();
    case JitterSpec::Distribution::kNormal: {
      // Box–Muller from two draws; 1 - u lies in (0, 1] so the log is finite.
      const double u1 = 1.0 - uniform01();
      const double u2 = uniform01();
      return j.scale_s * std::abs(std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2));
    }
    case JitterSpec::Distribution::kExponential:
      return -j.scale_s * std::log1p(-uniform01());
  }
  return 0.0;
}

bool LinkChannel::draw_loss() {
  // Fixed draws per transmitted message for each configured process, so one process's outcome
  // never shifts another's random stream.
  bool lost = false;
  if (spec_.loss.probability > 0) lost = uniform01() < spec_.loss.probability;
  if (spec_.loss.burst) {
    const GilbertElliott& ge = *spec_.loss.burst;
    const double loss_p = burst_bad_ ? ge.loss_in_bad : ge.loss_in_good;
    const bool burst_lost = uniform01() < loss_p;
    lost = lost || burst_lost;
    // Step the chain after deciding this message, ready for the next one.
    const double u = uniform01();
    burst_bad_ = burst_bad_ ? !(u < ge.p_bad_to_good) : (u < ge.p_good_to_bad);
  }
  return lost;
}

void LinkChannel::push(const Event& event, std::size_t payload_bytes) {
  pending_.push(Pending{event, next_order_++, payload_bytes});
}

void LinkChannel::drop_queued(const Queued& message, double now_s) {
  Event e;
  e.id = message.id;
  e.time_s = now_s;
  e.reason = DropReason::kQueueFull;
  e.submit_s = message.submit_s;
  push(e, message.payload_bytes);
}

void LinkChannel::start_transmission(const Queued& message) {
  const double tx_start_s = std::max(message.submit_s, tx_free_s_);
  Event e;
  e.id = message.id;
  e.submit_s = message.submit_s;
  if (in_outage(spec_.outages, tx_start_s)) {
    // The link is down: the message is discarded without occupying the transmitter.
    queued_bytes_ -= message.wire_bytes;
    tx_free_s_ = tx_start_s;
    e.time_s = tx_start_s;
    e.reason = DropReason::kOutage;
    push(e, message.payload_bytes);
    return;
  }
  const double tx_end_s = tx_start_s + serialisation_time_s(message.payload_bytes);
  tx_free_s_ = tx_end_s;
  current_ = InTransmission{message, tx_end_s};

  const bool lost = draw_loss();
  const double jitter_s = draw_jitter_s();
  const bool duplicate =
      spec_.duplicate_probability > 0 && uniform01() < spec_.duplicate_probability;
  const double copy_jitter_s = duplicate ? draw_jitter_s() : 0.0;

  if (lost) {
    e.time_s = tx_end_s;
    e.reason = DropReason::kLoss;
    push(e, message.payload_bytes);
    return;
  }
  const bool keep_order = !spec_.jitter.allow_reorder;
  double arrival_s = tx_end_s + spec_.delay_s + jitter_s;
  if (keep_order) arrival_s = std::max(arrival_s, last_arrival_s_);
  e.time_s = arrival_s;
  if (in_outage(spec_.outages, arrival_s)) {
    e.reason = DropReason::kOutage;
    push(e, message.payload_bytes);
    return;
  }
  e.delivered = true;
  last_arrival_s_ = std::max(last_arrival_s_, arrival_s);

  std::optional<Event> copy;
  if (duplicate) {
    double copy_s = tx_end_s + spec_.delay_s + copy_jitter_s;
    if (keep_order) copy_s = std::max(copy_s, last_arrival_s_);
    if (!in_outage(spec_.outages, copy_s)) {
      copy = e;
      copy->time_s = copy_s;
      copy->duplicate = true;
      last_arrival_s_ = std::max(last_arrival_s_, copy_s);
      // Both are pushed now, the copy second: it pops last unless it arrives strictly earlier.
      const bool copy_is_last = copy_s >= arrival_s;
      e.last_for_id = !copy_is_last;
      copy->last_for_id = copy_is_last;
    }
  }
  push(e, message.payload_bytes);
  if (copy) push(*copy, message.payload_bytes);
}

void LinkChannel::advance(double now_s) {
  for (;;) {
    if (current_ && current_->tx_end_s <= now_s) {
      queued_bytes_ -= current_->message.wire_bytes;
      current_.reset();
    }
    if (current_ || waiting_.empty()) return;
    const Queued next = waiting_.front();
    waiting_.pop_front();
    start_transmission(next);  // starts at max(submit, tx_free) <= now_s
  }
}

void LinkChannel::submit(std::uint64_t id, std::size_t payload_bytes, double now_s) {
  check_time(now_s);
  advance(now_s);
  const Queued message{id, payload_bytes, payload_bytes + spec_.framing_overhead_bytes, now_s};
  ++counters_.offered;
  counters_.bytes_offered += payload_bytes;

  const QueueSpec& q = spec_.queue;
  const auto fits = [&](std::size_t count, std::size_t bytes) {
    return (q.limit_messages == 0 || count + 1 <= q.limit_messages) &&
           (q.limit_bytes == 0 || bytes + message.wire_bytes <= q.limit_bytes);
  };
  if (!fits(queued_messages(), queued_bytes_)) {
    // Only waiting messages can be displaced, never the one on the wire.
    const std::size_t on_wire_count = current_ ? 1 : 0;
    const std::size_t on_wire_bytes = current_ ? current_->message.wire_bytes : 0;
    if (q.policy == QueueSpec::DropPolicy::kDropOldest && fits(on_wire_count, on_wire_bytes)) {
      while (!fits(queued_messages(), queued_bytes_)) {
        const Queued oldest = waiting_.front();
        waiting_.pop_front();
        queued_bytes_ -= oldest.wire_bytes;
        drop_queued(oldest, now_s);
      }
    } else {
      drop_queued(message, now_s);
      return;
    }
  }
  waiting_.push_back(message);
  queued_bytes_ += message.wire_bytes;
  advance(now_s);
}

std::vector<LinkChannel::Event> LinkChannel::poll(double now_s) {
  check_time(now_s);
  advance(now_s);
  std::vector<Event> out;
  while (!pending_.empty() && pending_.top().event.time_s <= now_s) {
    const Pending p = pending_.top();
    pending_.pop();
    const Event& e = p.event;
    if (e.delivered && e.duplicate) {
      ++counters_.duplicated;
    } else if (e.delivered) {
      ++counters_.delivered;
      counters_.bytes_delivered += p.payload_bytes;
      counters_.latency_sum_s += e.time_s - e.submit_s;
    } else if (e.reason == DropReason::kLoss) {
      ++counters_.dropped_loss;
    } else if (e.reason == DropReason::kQueueFull) {
      ++counters_.dropped_queue;
    } else if (e.reason == DropReason::kOutage) {
      ++counters_.dropped_outage;
    }
    out.push_back(e);
  }
  return out;
}

std::optional<double> LinkChannel::next_event_time() const {
  std::optional<double> next;
  if (!pending_.empty()) next = pending_.top().event.time_s;
  if (current_ && !waiting_.empty()) {
    next = next ? std::min(*next, current_->tx_end_s) : current_->tx_end_s;
  }
  return next;
}

std::uint64_t channel_seed(std::uint64_t run_seed, transport::Direction direction) {
  if (direction == transport::Direction::kLocal) {
    throw std::invalid_argument("channel_seed: the local direction has no channel");
  }
  const std::uint64_t k = direction == transport::Direction::kUplink ? 1 : 2;
  return splitmix64(run_seed + k * 0x9E3779B97F4A7C15ull);
}

Link::Link(const LinkProfile& profile, std::uint64_t run_seed)
    : profile_(profile),
      run_seed_(run_seed),
      uplink_(profile.uplink, channel_seed(run_seed, transport::Direction::kUplink)),
      downlink_(profile.downlink, channel_seed(run_seed, transport::Direction::kDownlink)) {}

LinkChannel& Link::channel(transport::Direction direction) {
  switch (direction) {
    case transport::Direction::kUplink: return uplink_;
    case transport::Direction::kDownlink: return downlink_;
    case transport::Direction::kLocal: break;
  }
  throw std::invalid_argument("Link::channel: the local direction does not cross the link");
}

std::optional<double> Link::next_event_time() const {
  const auto a = uplink_.next_event_time();
  const auto b = downlink_.next_event_time();
  if (a && b) return std::min(*a, *b);
  return a ? a : b;
}

}  // namespace teleprog::link
