#include "operator_station/world/world.h"

#include "operator_station/world/detail/evaluation.h"
#include "operator_station/world/detail/step.h"

#include <stdexcept>

namespace teleprog::world {

namespace {

// The scene, once X_WE is known to be finite (checked before the scene's poses).
Scene checked(Scene scene, const Pose& X_WE) {
  if (!geometry::is_finite(X_WE)) throw std::invalid_argument("World: X_WE is not finite");
  return scene;
}

}  // namespace

World::World(Scene scene, const WorldParams& params, const Pose& X_WE)
    : model_(checked(std::move(scene), X_WE), params), data_(model_, X_WE) {}

World::FrameId World::add_frame(const std::string& name, const Pose& X_WF) {
  if (!geometry::is_finite(X_WF)) throw std::invalid_argument("frame '" + name + "': pose not finite");
  const FrameId f = model_.add_frame(name);
  data_.X_WF.push_back(X_WF);
  configuration_changed();
  return f;
}

void World::set_frame_pose(FrameId f, const Pose& X_WF) {
  if (!geometry::is_finite(X_WF)) throw std::invalid_argument("set_frame_pose: pose not finite");
  data_.X_WF.at(static_cast<std::size_t>(f)) = X_WF;
  data_.state_now_valid = false;
}

void World::add_moving_body(const std::string& name, FrameId f, const Pose& X_FB,
                            const std::vector<Polyhedron>& pieces) {
  const int b = model_.add_moving_body(name, f, X_FB, pieces);
  data_.placement.push_back(model_.body(b).placement);
  configuration_changed();
}

int World::scene_body(const char* what, const std::string& name, bool fixed_ok) const {
  const int b = model_.find_body(name);
  const Object* o = b < 0 ? nullptr : model_.object(b);
  if (o == nullptr) throw std::invalid_argument(std::string(what) + ": unknown scene object '" + name + "'");
  if (!fixed_ok && o->fixed) throw std::invalid_argument(std::string(what) + ": '" + name + "' is fixed");
  return b;
}

void World::to_environment(int body) {
  BodyPlacement& at = data_.placement[static_cast<std::size_t>(body)];
  at.X_FB = data_.X_WF[static_cast<std::size_t>(at.frame)] * at.X_FB;
  at.frame = kEnvironment;
}

void World::ride_on_E(int body, const Pose& X_EB) {
  data_.placement[static_cast<std::size_t>(body)] = {kEndEffector, X_EB};
}

void World::grasp(const std::string& name) {
  const int b = scene_body("grasp", name, false);
  if (data_.held_body >= 0 && data_.held_body != b) release();
  const BodyPlacement& at = data_.placement[static_cast<std::size_t>(b)];
  if (at.frame == kEnvironment) ride_on_E(b, X_WE().inverse() * at.X_FB);
  data_.held_body = b;
  data_.held_name = name;
  configuration_changed();
}

void World::release() {
  if (data_.held_body < 0) return;
  to_environment(data_.held_body);
  data_.held_body = -1;
  data_.held_name.clear();
  configuration_changed();
}

void World::attach(const std::string& name) {
  const int b = scene_body("attach", name, false);
  const BodyPlacement& at = data_.placement[static_cast<std::size_t>(b)];
  attach(name, at.frame == kEnvironment ? Pose(X_WE().inverse() * at.X_FB) : at.X_FB);
}

void World::attach(const std::string& name, const Pose& X_EO) {
  const int b = scene_body("attach", name, false);
  if (!geometry::is_finite(X_EO)) throw std::invalid_argument("attach: pose of '" + name + "' is not finite");
  ride_on_E(b, X_EO);
  if (data_.held_body == b) {
    data_.held_body = -1;
    data_.held_name.clear();
  }
  configuration_changed();
}

void World::detach(const std::string& name) {
  const int b = scene_body("detach", name, true);
  if (data_.placement[static_cast<std::size_t>(b)].frame == kEnvironment) return;
  if (data_.held_body == b) {
    release();
    return;
  }
  to_environment(b);
  configuration_changed();
}

void World::move_object(const std::string& name, const Pose& X_WO) {
  const int b = scene_body("move_object", name, true);
  if (!geometry::is_finite(X_WO)) throw std::invalid_argument("move_object: pose of '" + name + "' is not finite");
  BodyPlacement& at = data_.placement[static_cast<std::size_t>(b)];
  if (at.frame != kEnvironment) {
    throw std::invalid_argument("move_object: '" + name + "' rides on E (detach it first)");
  }
  at.X_FB = X_WO;
  configuration_changed();
}

void World::set_task_flags(const std::string& name, bool fixed, bool movable, bool pushable) {
  const int b = scene_body("set_task_flags", name, true);
  if (fixed && data_.placement[static_cast<std::size_t>(b)].frame != kEnvironment) {
    throw std::invalid_argument("set_task_flags: '" + name + "' rides on E and cannot be fixed");
  }
  model_.set_task_flags(name, fixed, movable, pushable);
  configuration_changed();
}

void World::set_monitoring(const std::vector<NamePair>& wanted, const std::vector<NamePair>& unwanted) {
  for (const auto* list : {&wanted, &unwanted}) {
    for (const auto& p : *list) {
      for (const auto* n : {&p.first, &p.second}) {
        if (find_body(*n) < 0) {
          throw std::invalid_argument(std::string("unknown object '") + *n + "' in the " +
                                      (list == &wanted ? "wanted" : "unwanted") + " collision list");
        }
      }
    }
  }
  data_.monitoring.wanted = wanted;
  data_.monitoring.unwanted = unwanted;
  data_.monitoring.explicit_lists = true;
  configuration_changed();
}

void World::use_default_monitoring() {
  data_.monitoring.explicit_lists = false;
  configuration_changed();
}

const StepResult& World::step(const Pose& X_WE_commanded, const std::vector<Pose>& X_WF_commanded) {
  return detail::step(model_, data_, X_WE_commanded, X_WF_commanded);
}

const StepResult& World::step(const geometry::Displacement& delta_E) {
  return step(geometry::apply(X_WE(), delta_E));
}

const StepResult& World::evaluate() { return detail::evaluate(model_, data_); }

const StepResult& World::relocate(const Pose& X_WE, const std::vector<Pose>& X_WF) {
  const std::size_t nf = data_.X_WF.size();
  if (X_WF.size() + 1 != nf) {
    throw std::invalid_argument("relocate: expected " + std::to_string(nf - 1) + " frame poses, got " +
                                std::to_string(X_WF.size()));
  }
  bool finite = geometry::is_finite(X_WE);
  for (const auto& X : X_WF) finite = finite && geometry::is_finite(X);
  if (!finite) throw std::invalid_argument("relocate: pose not finite");
  return detail::relocate(model_, data_, X_WE, X_WF);
}

double World::separate(double max_m) { return detail::separate(model_, data_, max_m); }

Pose World::body_pose(int body) const {
  (void)data_.placement.at(static_cast<std::size_t>(body));  // std::out_of_range for an unknown body
  return detail::piece_pose(data_, body, data_.X_WF);
}

}  // namespace teleprog::world
