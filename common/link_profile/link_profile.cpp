#include "common/link_profile/link_profile.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace teleprog::link {
namespace {

std::string number(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

double required_probability(const config::Node& node, const std::string& key) {
  const config::Node child = node[key];
  const double value = child.as<double>();
  if (value < 0 || value > 1) {
    child.fail("expected a probability in [0, 1], found " + number(value));
  }
  return value;
}

double optional_non_negative(const config::Node& node, const std::string& key, double fallback) {
  return node.has(key) ? config::required_non_negative(node, key) : fallback;
}

std::size_t optional_size(const config::Node& node, const std::string& key, std::size_t fallback) {
  return node.has(key) ? static_cast<std::size_t>(node[key].as<std::uint64_t>()) : fallback;
}

JitterSpec parse_jitter(const config::Node& node) {
  node.check_keys({"distribution", "scale_s", "allow_reorder"});
  JitterSpec jitter;
  const config::Node dist = node["distribution"];
  const std::string name = dist.as<std::string>();
  if (name == "none") {
    jitter.distribution = JitterSpec::Distribution::kNone;
  } else if (name == "uniform") {
    jitter.distribution = JitterSpec::Distribution::kUniform;
  } else if (name == "normal") {
    jitter.distribution = JitterSpec::Distribution::kNormal;
  } else if (name == "exponential") {
    jitter.distribution = JitterSpec::Distribution::kExponential;
  } else {
    dist.fail("unknown distribution '" + name +
              "' (expected one of: none, uniform, normal, exponential)");
  }
  if (jitter.distribution == JitterSpec::Distribution::kNone) {
    jitter.scale_s = optional_non_negative(node, "scale_s", 0.0);
    if (jitter.scale_s != 0) node["scale_s"].fail("scale_s must be 0 when distribution is none");
  } else {
    jitter.scale_s = config::required_non_negative(node, "scale_s");
  }
  jitter.allow_reorder = node.optional<bool>("allow_reorder", false);
  return jitter;
}

QueueSpec parse_queue(const config::Node& node) {
  node.check_keys({"limit_bytes", "limit_messages", "policy"});
  QueueSpec queue;
  queue.limit_bytes = optional_size(node, "limit_bytes", 0);
  queue.limit_messages = optional_size(node, "limit_messages", 0);
  if (node.has("policy")) {
    const config::Node policy = node["policy"];
    const std::string name = policy.as<std::string>();
    if (name == "drop_newest") {
      queue.policy = QueueSpec::DropPolicy::kDropNewest;
    } else if (name == "drop_oldest") {
      queue.policy = QueueSpec::DropPolicy::kDropOldest;
    } else {
      policy.fail("unknown policy '" + name + "' (expected one of: drop_newest, drop_oldest)");
    }
  }
  return queue;
}

LossSpec parse_loss(const config::Node& node) {
  node.check_keys({"probability", "burst"});
  LossSpec loss;
  loss.probability = config::optional_probability(node, "probability", 0.0);
  if (node.has("burst")) {
    const config::Node burst = node["burst"];
    burst.check_keys({"p_good_to_bad", "p_bad_to_good", "loss_in_good", "loss_in_bad"});
    GilbertElliott ge;
    ge.p_good_to_bad = required_probability(burst, "p_good_to_bad");
    ge.p_bad_to_good = required_probability(burst, "p_bad_to_good");
    ge.loss_in_good = required_probability(burst, "loss_in_good");
    ge.loss_in_bad = required_probability(burst, "loss_in_bad");
    if (ge.p_good_to_bad > 0 && ge.p_bad_to_good == 0) {
      burst["p_bad_to_good"].fail("must be > 0 when p_good_to_bad > 0 (the bad state would absorb)");
    }
    loss.burst = ge;
  }
  return loss;
}

Outage parse_outage(const config::Node& node) {
  node.check_keys({"start_s", "duration_s", "period_s"});
  Outage outage;
  outage.start_s = config::required_non_negative(node, "start_s");
  outage.duration_s = config::required_non_negative(node, "duration_s");
  outage.period_s = optional_non_negative(node, "period_s", 0.0);
  if (outage.period_s > 0 && outage.period_s <= outage.duration_s) {
    node["period_s"].fail("expected period_s > duration_s (" + number(outage.duration_s) +
                          "), found " + number(outage.period_s));
  }
  return outage;
}

[[noreturn]] void invalid(const std::string& field, const std::string& what, double value) {
  throw std::invalid_argument("link direction spec: " + field + ": " + what + ", found " +
                              number(value));
}

void check_non_negative(const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0) invalid(field, "expected a finite value >= 0", value);
}

void check_probability(const std::string& field, double value) {
  if (!(value >= 0 && value <= 1)) invalid(field, "expected a probability in [0, 1]", value);
}

}  // namespace

DirectionSpec parse_direction(const config::Node& node) {
  node.check_keys({"delay_s", "jitter", "bandwidth_bps", "framing_overhead_bytes", "queue", "loss",
                   "duplicate_probability", "outages"});
  DirectionSpec spec;
  spec.delay_s = config::required_non_negative(node, "delay_s");
  if (node.has("jitter")) spec.jitter = parse_jitter(node["jitter"]);
  spec.bandwidth_bps = optional_non_negative(node, "bandwidth_bps", 0.0);
  spec.framing_overhead_bytes = optional_size(node, "framing_overhead_bytes", 0);
  if (node.has("queue")) spec.queue = parse_queue(node["queue"]);
  if (node.has("loss")) spec.loss = parse_loss(node["loss"]);
  spec.duplicate_probability = config::optional_probability(node, "duplicate_probability", 0.0);
  if (node.has("outages")) {
    const config::Node list = node["outages"];
    if (!list.is_sequence()) list.fail("expected a list of outages");
    for (std::size_t i = 0; i < list.size(); ++i) spec.outages.push_back(parse_outage(list.at(i)));
  }
  return spec;
}

LinkProfile parse_profile(const config::Node& root) {
  root.check_keys({"name", "description", "uplink", "downlink"});
  LinkProfile profile;
  profile.name = root.required<std::string>("name");
  profile.description = root.optional<std::string>("description", "");
  profile.uplink = parse_direction(root["uplink"]);
  profile.downlink = parse_direction(root["downlink"]);
  return profile;
}

LinkProfile load_profile(const std::string& path) {
  const config::Document doc = config::load_file(path);
  return parse_profile(doc.root());
}

void validate(const DirectionSpec& spec) {
  check_non_negative("delay_s", spec.delay_s);
  check_non_negative("jitter.scale_s", spec.jitter.scale_s);
  check_non_negative("bandwidth_bps", spec.bandwidth_bps);
  check_probability("loss.probability", spec.loss.probability);
  if (spec.loss.burst) {
    const GilbertElliott& ge = *spec.loss.burst;
    check_probability("loss.burst.p_good_to_bad", ge.p_good_to_bad);
    check_probability("loss.burst.p_bad_to_good", ge.p_bad_to_good);
    check_probability("loss.burst.loss_in_good", ge.loss_in_good);
    check_probability("loss.burst.loss_in_bad", ge.loss_in_bad);
  }
  check_probability("duplicate_probability", spec.duplicate_probability);
  for (std::size_t i = 0; i < spec.outages.size(); ++i) {
    const Outage& o = spec.outages[i];
    const std::string field = "outages[" + std::to_string(i) + "]";
    check_non_negative(field + ".start_s", o.start_s);
    check_non_negative(field + ".duration_s", o.duration_s);
    check_non_negative(field + ".period_s", o.period_s);
    if (o.period_s > 0 && o.period_s <= o.duration_s) {
      invalid(field + ".period_s", "expected period_s > duration_s", o.period_s);
    }
  }
}

const char* drop_reason_name(DropReason reason) {
  switch (reason) {
    case DropReason::kNone: return "";
    case DropReason::kLoss: return "loss";
    case DropReason::kQueueFull: return "queue_full";
    case DropReason::kOutage: return "outage";
  }
  return "";
}

const char* distribution_name(JitterSpec::Distribution distribution) {
  switch (distribution) {
    case JitterSpec::Distribution::kNone: return "none";
    case JitterSpec::Distribution::kUniform: return "uniform";
    case JitterSpec::Distribution::kNormal: return "normal";
    case JitterSpec::Distribution::kExponential: return "exponential";
  }
  return "none";
}

const char* drop_policy_name(QueueSpec::DropPolicy policy) {
  return policy == QueueSpec::DropPolicy::kDropOldest ? "drop_oldest" : "drop_newest";
}

bool in_outage(const std::vector<Outage>& outages, double t_s) {
  for (const Outage& o : outages) {
    if (t_s < o.start_s) continue;
    const double since_s = t_s - o.start_s;
    const double phase_s = o.period_s > 0 ? std::fmod(since_s, o.period_s) : since_s;
    if (phase_s < o.duration_s) return true;
  }
  return false;
}

double stationary_loss_rate(const LossSpec& loss) {
  double burst_rate = 0;
  if (loss.burst) {
    const GilbertElliott& ge = *loss.burst;
    const double total = ge.p_good_to_bad + ge.p_bad_to_good;
    const double pi_bad = total > 0 ? ge.p_good_to_bad / total : 0.0;  // starts good: stays good
    burst_rate = (1 - pi_bad) * ge.loss_in_good + pi_bad * ge.loss_in_bad;
  }
  return 1 - (1 - loss.probability) * (1 - burst_rate);
}

}  // namespace teleprog::link
