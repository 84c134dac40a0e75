#include "tools/sweep/sweep_config.h"

#include "common/config/config.h"
#include "common/runtime/runtime.h"
#include "operator_station/supervisor/supervisor.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace teleprog::sweep {
namespace {

/// A list node: a sequence, or one scalar standing for a list of one.
template <typename T, typename F>
std::vector<T> list_of(const config::Node& node, F item) {
  std::vector<T> out;
  if (!node.is_sequence()) {
    out.push_back(item(node));
    return out;
  }
  if (node.size() == 0) node.fail("expected a non-empty list");
  for (std::size_t i = 0; i < node.size(); ++i) out.push_back(item(node.at(i)));
  return out;
}

std::string existing_file(const config::Node& node) {
  const std::string path = node.as<std::string>();
  try {
    runtime::find_project_file(path);
  } catch (const std::runtime_error& e) {
    node.fail(std::string("no such file: ") + e.what());
  }
  return path;
}

/// One entry of `scenarios`: a file, {file, program}, or a generated task (one spec per motion count).
std::vector<ScenarioSpec> scenario_entry(const config::Node& n) {
  if (!n.is_map()) return {{n.as<std::string>(), existing_file(n), "", std::nullopt}};
  n.check_keys({"file", "program", "generated"});
  if (!n.has("generated")) {
    ScenarioSpec s;
    s.file = existing_file(n["file"]);
    if (n.has("program")) s.program = existing_file(n["program"]);
    s.label = s.program.empty() ? s.file : s.file + "+" + s.program;
    return {s};
  }
  if (n.has("file") || n.has("program")) n.fail("a generated task has no file or program");
  const config::Node g = n["generated"];
  g.check_keys({"motions", "motion_s"});
  const double motion_s = g.optional<double>("motion_s", 1.0);
  if (!(motion_s > 0)) g["motion_s"].fail("must be > 0");
  std::vector<ScenarioSpec> specs;
  for (const int m : list_of<int>(g["motions"], [](const config::Node& x) {
         const int v = x.as<int>();
         if (v < 1) x.fail("must be >= 1");
         return v;
       })) {
    specs.push_back({fmt::format("generated:motions={},motion_s={:g}", m, motion_s), "", "", TaskSpec{m, motion_s}});
  }
  return specs;
}

std::vector<ScenarioSpec> scenarios_of(const config::Node& node) {
  std::vector<ScenarioSpec> out;
  for (const auto& entry : list_of<std::vector<ScenarioSpec>>(node, scenario_entry)) {
    out.insert(out.end(), entry.begin(), entry.end());
  }
  return out;
}

std::vector<LinkSpec> links_of(const config::Node& node) {
  return list_of<LinkSpec>(node, [](const config::Node& n) {
    if (!n.is_map()) return LinkSpec{existing_file(n), {std::nullopt}};
    n.check_keys({"profile", "tau_s"});
    LinkSpec l{existing_file(n["profile"]), {std::nullopt}};
    if (n.has("tau_s")) {
      l.taus.clear();
      for (const double tau : list_of<double>(n["tau_s"], [](const config::Node& x) {
             const double v = x.as<double>();
             if (v < 0) x.fail("a one-way delay must be >= 0 s, found " + std::to_string(v));
             return v;
           })) {
        l.taus.emplace_back(tau);
      }
    }
    return l;
  });
}

std::vector<FaultSpec> faults_of(const config::Node& node, GridSpec& grid) {
  node.check_keys({"p", "n", "kinds"});
  if (node.has("kinds")) grid.kinds = scenario::parse_fault_kinds(node["kinds"]);  // the scenario schema's names
  if (node.has("p") == node.has("n")) node.fail("give the injected error rate as p (per motion) or as n, not both or neither");
  if (node.has("p")) {
    return list_of<FaultSpec>(node["p"], [](const config::Node& x) {
      const double p = x.as<double>();
      if (!(p >= 0 && p <= 1)) x.fail("a per-motion probability must be in [0, 1], found " + std::to_string(p));
      return FaultSpec{p, std::nullopt};
    });
  }
  return list_of<FaultSpec>(node["n"], [](const config::Node& x) {
    const double n = x.as<double>();
    if (!(n >= 1)) x.fail("n (motions per error) must be >= 1, found " + std::to_string(n));
    return FaultSpec{1.0 / n, n};  // n = 1 / p
  });
}

GridSpec grid_of(const config::Node& node) {
  node.check_keys({"scenarios", "policies", "links", "seeds", "faults"});
  GridSpec g;
  g.scenarios = scenarios_of(node["scenarios"]);
  g.policies = list_of<std::string>(node["policies"], [](const config::Node& x) {
    const std::string p = x.as<std::string>();
    try {
      supervisor::policy_from_name(p);
    } catch (const std::invalid_argument& e) {
      x.fail(e.what());
    }
    return p;
  });
  g.links = links_of(node["links"]);
  if (node.has("seeds")) g.seeds = list_of<std::uint64_t>(node["seeds"], [](const config::Node& x) { return x.as<std::uint64_t>(); });
  if (node.has("faults")) g.faults = faults_of(node["faults"], g);
  return g;
}

SweepConfig config_of(const config::Node& root, const std::string& source) {
  root.check_keys({"name", "description", "max_time_s", "max_recoveries", "jump_idle", "plots", "marks", "grids"});
  SweepConfig c;
  c.source = source;
  c.name = root.required<std::string>("name");
  c.description = root.optional<std::string>("description", "");
  c.max_time_s = root.optional<double>("max_time_s", c.max_time_s);
  if (!(c.max_time_s > 0)) root["max_time_s"].fail("must be > 0");
  c.max_recoveries = root.optional<int>("max_recoveries", c.max_recoveries);
  if (c.max_recoveries < 0) root["max_recoveries"].fail("must be >= 0");
  c.jump_idle = root.optional<bool>("jump_idle", c.jump_idle);
  if (root.has("plots")) {
    c.plots = list_of<std::string>(root["plots"], [](const config::Node& x) {
      const std::string p = x.as<std::string>();
      if (p != "fig1" && p != "fig3" && p != "ratio" && p != "worked") x.fail("unknown plot '" + p + "' (expected fig1, fig3, ratio or worked)");
      return p;
    });
  }
  if (root.has("marks")) {
    c.marks = list_of<Mark>(root["marks"], [](const config::Node& x) {
      x.check_keys({"label", "link"});
      return Mark{x.required<std::string>("label"), existing_file(x["link"])};
    });
  }
  c.grids = list_of<GridSpec>(root["grids"], grid_of);
  return c;
}

std::string number(double v) { return fmt::format("{:g}", v); }

}  // namespace

std::string GridPoint::key() const {
  std::string k = "scenario=" + scenario.label + "|policy=" + policy + "|link=" + link;
  k += "|tau_s=" + (tau_s ? number(*tau_s) : std::string("profile"));
  k += "|seed=" + std::to_string(seed);
  k += "|fault_p=" + (fault ? number(fault->p) : std::string("scenario"));
  return k;
}

SweepConfig load_sweep_config(const std::string& path) {
  const config::Document doc = config::load_file(path);
  return config_of(doc.root(), path);
}

SweepConfig sweep_config_from_text(const std::string& text, const std::string& name) {
  const config::Document doc = config::load_string(text, name);
  return config_of(doc.root(), name);
}

std::vector<GridPoint> expand(const SweepConfig& config) {
  std::vector<GridPoint> points;
  for (const auto& g : config.grids) {
    const std::vector<std::optional<FaultSpec>> faults =
        g.faults.empty() ? std::vector<std::optional<FaultSpec>>{std::nullopt}
                         : std::vector<std::optional<FaultSpec>>(g.faults.begin(), g.faults.end());
    for (const auto& s : g.scenarios) {
      for (const auto& policy : g.policies) {
        for (const auto& link : g.links) {
          for (const auto& tau : link.taus) {
            for (const auto seed : g.seeds) {
              for (const auto& fault : faults) {
                points.push_back({points.size(), s, policy, link.file, tau, seed, fault, g.kinds});
              }
            }
          }
        }
      }
    }
  }
  return points;
}

}  // namespace teleprog::sweep
