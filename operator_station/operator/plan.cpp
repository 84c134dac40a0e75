#include "operator_station/operator/plan.h"

#include <cmath>
#include <iterator>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace teleprog::scripted {

namespace {

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

const char* const kActionNames[] = {"move_to", "approach", "mode",    "slide",  "pivot",
                                    "push",    "grasp",    "release", "insert"};

double positive(const config::Node& parent, const std::string& key, double fallback) {
  if (!parent.has(key)) return fallback;
  const config::Node n = parent[key];
  const double v = n.as<double>();
  if (!(v > 0)) n.fail("expected a value > 0, found " + num(v));
  return v;
}

double non_negative(const config::Node& parent, const std::string& key, double fallback) {
  if (!parent.has(key)) return fallback;
  const config::Node n = parent[key];
  const double v = n.as<double>();
  if (v < 0) n.fail("expected a value >= 0, found " + num(v));
  return v;
}

std::optional<double> optional_positive(const config::Node& parent, const std::string& key) {
  if (!parent.has(key)) return std::nullopt;
  return positive(parent, key, 0.0);
}

Vector3 unit_vector(const config::Node& parent, const std::string& key) {
  const config::Node n = parent[key];
  const Vector3 v = n.as<Vector3>();
  if (v.norm() < 1e-9) n.fail("must not be zero");
  return v.normalized();
}

filter::Mode mode_of(const config::Node& n) {
  const std::string name = n.as<std::string>();
  const auto m = parse_mode(name);
  if (!m) {
    n.fail("unknown mode '" + name +
           "' (expected free, free_general, free_freeze_position, free_freeze_orientation, freeze, "
           "slide, pivot, push, push_align)");
  }
  return *m;
}

OperatorParams parse_operator(const config::Node& n) {
  n.check_keys({"speed_m_per_s", "speed_rad_per_s", "ramp_time_s", "input_rate_hz",
                "press_speed_m_per_s", "tremor_amplitude_m", "tremor_amplitude_rad",
                "tremor_frequency_hz", "seed", "timeout_s", "position_tolerance_m",
                "orientation_tolerance_rad"});
  OperatorParams p;
  p.speed_m_per_s = positive(n, "speed_m_per_s", p.speed_m_per_s);
  p.speed_rad_per_s = positive(n, "speed_rad_per_s", p.speed_rad_per_s);
  p.ramp_time_s = non_negative(n, "ramp_time_s", p.ramp_time_s);
  p.input_rate_hz = positive(n, "input_rate_hz", p.input_rate_hz);
  p.press_speed_m_per_s = non_negative(n, "press_speed_m_per_s", p.press_speed_m_per_s);
  p.tremor_amplitude_m = non_negative(n, "tremor_amplitude_m", p.tremor_amplitude_m);
  p.tremor_amplitude_rad = non_negative(n, "tremor_amplitude_rad", p.tremor_amplitude_rad);
  if (n.has("tremor_frequency_hz")) {
    const config::Node f = n["tremor_frequency_hz"];
    if (f.is_sequence()) {
      const auto band = f.as<std::vector<double>>();
      if (band.size() != 2) f.fail("expected [low, high] or one number, found " + std::to_string(band.size()) + " numbers");
      if (!(band[0] > 0 && band[1] > band[0])) {
        f.fail("expected 0 < low < high, found [" + num(band[0]) + ", " + num(band[1]) + "]");
      }
      p.tremor_low_hz = band[0];
      p.tremor_high_hz = band[1];
    } else {
      const double c = f.as<double>();
      if (!(c > 2.0)) f.fail("expected a centre frequency > 2 Hz (band centre ± 2 Hz), found " + num(c));
      p.tremor_low_hz = c - 2.0;
      p.tremor_high_hz = c + 2.0;
    }
    if (!(p.tremor_high_hz < 0.5 * p.input_rate_hz)) {
      f.fail("a tremor band up to " + num(p.tremor_high_hz) + " Hz needs input_rate_hz > " +
             num(2 * p.tremor_high_hz) + ", found " + num(p.input_rate_hz));
    }
  } else if (!(p.tremor_high_hz < 0.5 * p.input_rate_hz) &&
             (p.tremor_amplitude_m > 0 || p.tremor_amplitude_rad > 0)) {
    n["input_rate_hz"].fail("the default tremor band up to " + num(p.tremor_high_hz) +
                            " Hz needs input_rate_hz > " + num(2 * p.tremor_high_hz) + ", found " +
                            num(p.input_rate_hz));
  }
  p.seed = n.optional<std::uint64_t>("seed", p.seed);
  p.timeout_s = positive(n, "timeout_s", p.timeout_s);
  p.position_tolerance_m = positive(n, "position_tolerance_m", p.position_tolerance_m);
  p.orientation_tolerance_rad = positive(n, "orientation_tolerance_rad", p.orientation_tolerance_rad);
  return p;
}

Until parse_until(const config::Node* n, const OperatorParams& op) {
  Until u;
  u.position_tolerance_m = op.position_tolerance_m;
  u.orientation_tolerance_rad = op.orientation_tolerance_rad;
  u.timeout_s = op.timeout_s;
  if (!n) return u;
  n->check_keys({"contact_with", "contact_type", "pose_reached", "timeout_s"});
  if (n->has("contact_with")) {
    const config::Node c = (*n)["contact_with"];
    u.contact_with = c.as<std::string>();
    if (u.contact_with->empty()) c.fail("empty object name");
    u.where_contact_with = Location::of(c);
  }
  if (n->has("contact_type")) {
    const config::Node c = (*n)["contact_type"];
    const std::string name = c.as<std::string>();
    u.contact_type = parse_contact_type(name);
    if (!u.contact_type) {
      c.fail("unknown contact type '" + name +
             "' (expected vertex/face, face/vertex, edge/face, face/edge, face/face, "
             "edge/edge (crossing), edge/edge (parallel), vertex/edge, edge/vertex, vertex/vertex)");
    }
  }
  if (n->has("pose_reached")) {
    const config::Node pr = (*n)["pose_reached"];
    if (pr.is_map()) {
      pr.check_keys({"position_m", "orientation_rad"});
      u.position_tolerance_m = positive(pr, "position_m", u.position_tolerance_m);
      u.orientation_tolerance_rad = positive(pr, "orientation_rad", u.orientation_tolerance_rad);
      u.pose_reached = true;
    } else {
      u.pose_reached = pr.as<bool>();
    }
  }
  u.timeout_s = positive(*n, "timeout_s", u.timeout_s);
  return u;
}

void parse_move_to(const config::Node& m, Step& st) {
  m.check_keys({"pose", "relative_to", "offset_m", "rpy_rad", "frame"});
  if (m.has("frame")) {
    const config::Node f = m["frame"];
    const std::string name = f.as<std::string>();
    if (name == "wrist") {
      st.target.frame = TargetFrame::wrist;
    } else if (name == "held") {
      st.target.frame = TargetFrame::held;
    } else {
      f.fail("unknown frame '" + name + "' (expected wrist or held)");
    }
  }
  const bool pose = m.has("pose"), rel = m.has("relative_to");
  if (pose == rel) m.fail("needs exactly one of 'pose' or 'relative_to'");
  if (pose) {
    if (m.has("offset_m") || m.has("rpy_rad")) {
      m[m.has("offset_m") ? "offset_m" : "rpy_rad"].fail("only with relative_to (pose gives the whole target)");
    }
    st.target.X_W_target = scenario::parse_pose(m["pose"]);
  } else {
    const config::Node r = m["relative_to"];
    st.target.relative_to = r.as<std::string>();
    if (st.target.relative_to->empty()) r.fail("empty object name");
    st.target.where_relative_to = Location::of(r);
    st.target.offset_m_W = m.optional<Vector3>("offset_m", Vector3::Zero());
    if (m.has("rpy_rad")) st.target.rpy_rad = m.required<Vector3>("rpy_rad");
  }
}

void parse_linear(const config::Node& a, Step& st, bool allow_distance) {
  if (allow_distance) {
    a.check_keys({"direction", "distance_m", "max_distance_m"});
    st.distance_m = optional_positive(a, "distance_m");
  } else {
    a.check_keys({"direction", "max_distance_m"});
  }
  st.direction_W = unit_vector(a, "direction");
  st.max_distance_m = optional_positive(a, "max_distance_m");
}

Step parse_step(const config::Node& s, const OperatorParams& op) {
  Step st;
  st.where = Location::of(s);
  st.until = parse_until(nullptr, op);
  if (!s.is_map()) {
    if (s.yaml().IsScalar() && s.yaml().Scalar() == "release") {
      st.action = Action::release;
      return st;
    }
    s.fail("expected a step map such as {approach: {...}} (or 'release')");
  }
  s.check_keys({"move_to", "approach", "mode", "slide", "pivot", "push", "grasp", "release", "insert",
                "until", "in_mode", "speed_m_per_s", "speed_rad_per_s", "label"});
  std::string found;
  for (const std::string& k : s.keys()) {
    for (std::size_t i = 0; i < std::size(kActionNames); ++i) {
      if (k != kActionNames[i]) continue;
      if (!found.empty()) s.fail("a step has one action, found both '" + found + "' and '" + k + "'");
      found = k;
      st.action = static_cast<Action>(i);
    }
  }
  if (found.empty()) {
    s.fail("a step needs one action (move_to, approach, mode, slide, pivot, push, grasp, release, insert)");
  }
  if (s.has("until")) {
    const config::Node u = s["until"];
    st.until = parse_until(&u, op);
  }
  st.label = s.optional<std::string>("label", "");
  if (s.has("speed_m_per_s")) st.speed_m_per_s = positive(s, "speed_m_per_s", 0.0);
  if (s.has("speed_rad_per_s")) st.speed_rad_per_s = positive(s, "speed_rad_per_s", 0.0);
  if (s.has("in_mode")) {
    if (st.action == Action::mode || st.action == Action::slide || st.action == Action::pivot) {
      s["in_mode"].fail(std::string("not allowed with ") + to_string(st.action) +
                        " (the action sets the mode)");
    }
    st.mode = mode_of(s["in_mode"]);
  }
  const bool contact = st.until.has_contact_condition();
  const std::string& key = found;
  switch (st.action) {
    case Action::move_to:
      parse_move_to(s[key], st);
      st.until.pose_reached = true;
      break;
    case Action::approach:
      parse_linear(s[key], st, false);
      if (!contact) s.fail("approach needs an until contact condition (contact_with or contact_type)");
      break;
    case Action::slide:
    case Action::push:
      parse_linear(s[key], st, true);
      if (!st.distance_m && !contact) {
        s[key].fail(key + " needs distance_m or an until contact condition (contact_with or contact_type)");
      }
      if (st.action == Action::slide) st.mode = filter::Mode::slide;
      break;
    case Action::pivot: {
      const config::Node a = s[key];
      a.check_keys({"axis", "angle_rad", "max_angle_rad"});
      st.axis_W = unit_vector(a, "axis");
      if (a.has("angle_rad")) {
        const config::Node an = a["angle_rad"];
        const double v = an.as<double>();
        if (v == 0.0) an.fail("must not be zero");
        st.angle_rad = std::abs(v);
        if (v < 0) st.axis_W = -st.axis_W;
      }
      st.max_angle_rad = optional_positive(a, "max_angle_rad");
      if (!st.angle_rad && !contact) {
        a.fail("pivot needs angle_rad or an until contact condition (contact_with or contact_type)");
      }
      st.mode = filter::Mode::pivot;
      break;
    }
    case Action::mode:
      st.mode = mode_of(s[key]);
      break;
    case Action::grasp: {
      const config::Node g = s[key];
      if (g.is_map()) g.check_keys({"object"});
      const config::Node name = g.is_map() ? g["object"] : g;
      st.object = name.as<std::string>();
      if (st.object.empty()) name.fail("empty object name");
      st.where_object = Location::of(name);
      break;
    }
    case Action::release: {
      const YAML::Node v = s.yaml()["release"];
      const bool empty = v.IsNull() || (v.IsMap() && v.size() == 0) ||
                         (v.IsScalar() && (v.Scalar() == "true" || v.Scalar().empty()));
      if (!empty) s.fail("release takes no arguments (write '- release' or 'release: {}')");
      break;
    }
    case Action::insert: {
      const config::Node a = s[key];
      a.check_keys({"hole", "depth_m", "clearance_m", "axis"});
      st.insert.hole = a.required<std::string>("hole");
      if (st.insert.hole.empty()) a["hole"].fail("empty hole name");
      (void)a["depth_m"];  // required: throws "missing field"
      st.insert.depth_m = positive(a, "depth_m", 0.0);
      st.insert.clearance_m = non_negative(a, "clearance_m", 0.0);
      if (a.has("axis")) st.insert.axis_W = unit_vector(a, "axis");
      break;
    }
  }
  return st;
}

std::string scene_names(const world::Scene& scene) {
  std::string s;
  for (const auto& o : scene.objects) s += (s.empty() ? "" : ", ") + o.name;
  return s;
}

[[noreturn]] void fail_at(const Location& l, const std::string& message) {
  throw config::Error(l.file, l.line, l.column, l.field, message);
}

}  // namespace

std::string Location::str() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (line > 0 && column > 0) s += ":" + std::to_string(column);
  if (!field.empty()) s += ": " + field;
  return s;
}

Location Location::of(const config::Node& node) {
  return {node.file(), node.line(), node.column(), node.path()};
}

const char* to_string(Action a) {
  const auto i = static_cast<std::size_t>(a);
  return i < std::size(kActionNames) ? kActionNames[i] : "?";
}

bool needs_contact(Action action) {
  return action == Action::slide || action == Action::pivot || action == Action::push;
}

int restart_fallback(const Plan& plan, int index) {
  if (index < 0 || index >= static_cast<int>(plan.steps.size())) {
    throw std::out_of_range("restart_fallback: step " + std::to_string(index) + " of a plan of " +
                            std::to_string(plan.steps.size()) + " steps");
  }
  for (int k = index - 1; k >= 0; --k) {
    if (plan.steps[static_cast<std::size_t>(k)].action == Action::approach) return k;
  }
  return -1;
}

std::optional<filter::Mode> parse_mode(const std::string& name) {
  using filter::Mode;
  if (name == "free") return Mode::free_general;
  for (Mode m : {Mode::free_general, Mode::free_freeze_position, Mode::free_freeze_orientation,
                 Mode::freeze, Mode::slide, Mode::pivot, Mode::push, Mode::push_align}) {
    if (name == filter::to_string(m)) return m;
  }
  return std::nullopt;
}

std::optional<world::ContactType> parse_contact_type(const std::string& name) {
  using world::ContactType;
  if (name == "edge/edge-crossing") return ContactType::edge_edge_crossing;
  if (name == "edge/edge-parallel") return ContactType::edge_edge_parallel;
  for (int i = 0; i <= static_cast<int>(ContactType::vertex_vertex); ++i) {
    const auto t = static_cast<ContactType>(i);
    if (name == world::to_string(t)) return t;
  }
  return std::nullopt;
}

Plan load_plan(const config::Node& plan) {
  plan.check_keys({"operator", "steps"});
  Plan p;
  p.where = Location::of(plan);
  if (plan.has("operator")) p.op = parse_operator(plan["operator"]);
  const config::Node steps = plan["steps"];
  if (!steps.is_sequence()) steps.fail("expected a list of steps");
  if (steps.size() == 0) steps.fail("the plan has no steps");
  for (std::size_t i = 0; i < steps.size(); ++i) p.steps.push_back(parse_step(steps.at(i), p.op));
  return p;
}

Plan load_plan_file(const std::string& scenario_path) {
  const config::Document doc = config::load_file(scenario_path);
  return load_plan(doc.root()["plan"]);
}

void check_plan(const Plan& plan, const world::Scene& scene) {
  auto require = [&](const std::string& name, const Location& where) -> const world::Object& {
    const world::Object* o = scene.find(name);
    if (!o) fail_at(where, "unknown object '" + name + "' (the scene has: " + scene_names(scene) + ")");
    return *o;
  };
  for (const Step& s : plan.steps) {
    if (s.until.contact_with) require(*s.until.contact_with, s.until.where_contact_with);
    if (s.action == Action::move_to && s.target.relative_to) {
      require(*s.target.relative_to, s.target.where_relative_to);
    }
    if (s.action == Action::grasp) {
      const world::Object& o = require(s.object, s.where_object);
      if (o.fixed) fail_at(s.where_object, "cannot grasp '" + s.object + "': it is fixed");
    }
  }
}

}  // namespace teleprog::scripted
