#pragma once
// Link profiles: what one direction of an emulated link does to the messages it carries, and the
// YAML files (configs/links/*.yaml) that describe them. Schema and semantics: docs/link_model.md.
//
// All times are seconds, rates bit/s, sizes bytes, probabilities in [0, 1].

#include "common/config/config.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::link {

/// Random extra delay added to each message's arrival, drawn per message.
struct JitterSpec {
  enum class Distribution { kNone, kUniform, kNormal, kExponential };
  /// kUniform: U[0, scale_s]; kNormal: |N(0, scale_s)| (half-normal, never negative; scale_s is
  /// the standard deviation of the underlying normal); kExponential: mean scale_s.
  Distribution distribution = Distribution::kNone;
  double scale_s = 0;
  /// false: arrival = max(arrival, previous arrival), so messages keep their order.
  bool allow_reorder = false;
};

/// Two-state (good/bad) Gilbert–Elliott loss chain, stepped once per transmitted message.
struct GilbertElliott {
  double p_good_to_bad = 0;  ///< per-message probability of moving good -> bad
  double p_bad_to_good = 0;  ///< per-message probability of moving bad -> good
  double loss_in_good = 0;   ///< loss probability while good
  double loss_in_bad = 1;    ///< loss probability while bad
};

/// Loss: an independent Bernoulli draw with `probability`, and optionally a burst chain; a
/// message is lost when either says so.
struct LossSpec {
  double probability = 0;
  std::optional<GilbertElliott> burst;
};

/// A window [start_s, start_s + duration_s) of mission time during which the link is down,
/// repeated every period_s when period_s > 0 (then period_s > duration_s).
struct Outage {
  double start_s = 0;
  double duration_s = 0;
  double period_s = 0;  ///< 0: once; else repeats
};

/// The transmit queue: messages waiting for or in transmission. 0 = unlimited.
struct QueueSpec {
  std::size_t limit_bytes = 0;     ///< limit on wire bytes (payload + framing) in the queue
  std::size_t limit_messages = 0;  ///< limit on messages in the queue
  enum class DropPolicy { kDropNewest, kDropOldest };
  DropPolicy policy = DropPolicy::kDropNewest;
};

/// Everything one direction of the link does.
struct DirectionSpec {
  double delay_s = 0;                      ///< one-way propagation delay
  JitterSpec jitter;
  double bandwidth_bps = 0;                ///< 0 = unlimited (no serialisation time)
  std::size_t framing_overhead_bytes = 0;  ///< added to every message's payload on the wire
  QueueSpec queue;
  LossSpec loss;
  double duplicate_probability = 0;        ///< chance that a delivered message arrives twice
  std::vector<Outage> outages;
};

/// A named pair of directions: uplink = station -> workcell, downlink = workcell -> station.
struct LinkProfile {
  std::string name, description;
  DirectionSpec uplink, downlink;
};

/// Loads and validates a profile file. @throws config::Error "FILE:LINE:COL: FIELD: MESSAGE" for
/// unreadable files, YAML syntax errors, unknown keys (at every level), missing required fields,
/// wrong types and out-of-range values (negative delay, bandwidth, durations; probabilities
/// outside [0, 1]; period_s <= duration_s).
LinkProfile load_profile(const std::string& path);
/// Validates an already loaded document root; same errors as load_profile.
LinkProfile parse_profile(const config::Node& root);
/// Validates one direction map (the value of `uplink:` or `downlink:`).
DirectionSpec parse_direction(const config::Node& node);

/// Checks a spec built in code (the same rules as the loader). @throws std::invalid_argument
/// naming the field and value.
void validate(const DirectionSpec& spec);

/// Why a message did not arrive.
enum class DropReason { kNone, kLoss, kQueueFull, kOutage };
/// "", "loss", "queue_full", "outage".
const char* drop_reason_name(DropReason reason);
/// "none", "uniform", "normal", "exponential".
const char* distribution_name(JitterSpec::Distribution distribution);
/// "drop_newest", "drop_oldest".
const char* drop_policy_name(QueueSpec::DropPolicy policy);

/// True when t_s lies inside one of the outage windows (half-open: the end instant is up).
bool in_outage(const std::vector<Outage>& outages, double t_s);

/// Long-run fraction of messages lost by `loss` (independent and burst combined), for checks
/// and reports: 1 - (1 - p) (1 - (pi_g l_g + pi_b l_b)), pi_b = p_gb / (p_gb + p_bg).
double stationary_loss_rate(const LossSpec& loss);

}  // namespace teleprog::link
