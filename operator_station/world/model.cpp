#include "operator_station/world/model.h"

#include <stdexcept>

namespace teleprog::world {

WorldModel::WorldModel(Scene scene, const WorldParams& params)
    : params_(params), scene_(std::move(scene)), engine_(params.distance), frame_names_{"E"} {
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    const Object& o = scene_.objects[i];
    if (!geometry::is_finite(o.X_WO)) {
      throw std::invalid_argument("World: pose of '" + o.name + "' is not finite");
    }
    BodyModel b;
    b.name = o.name;
    b.shape = o.shape;
    for (const auto& piece : o.pieces) b.pieces.push_back(engine_.add_shape(piece));
    b.scene_object = static_cast<int>(i);
    b.placement = {kEnvironment, o.X_WO};
    bodies_.push_back(std::move(b));
  }
}

int WorldModel::find_body(const std::string& name) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const Object* WorldModel::object(int b) const {
  const int o = body(b).scene_object;
  return o < 0 ? nullptr : &scene_.objects[static_cast<std::size_t>(o)];
}

void WorldModel::set_task_flags(const std::string& name, bool fixed, bool movable, bool pushable) {
  for (auto& o : scene_.objects) {
    if (o.name != name) continue;
    o.fixed = fixed;
    o.movable = movable;
    o.pushable = pushable;
    return;
  }
  throw std::invalid_argument("set_task_flags: no scene object '" + name + "'");
}

FrameId WorldModel::add_frame(const std::string& name) {
  frame_names_.push_back(name);
  return static_cast<FrameId>(frame_names_.size()) - 1;
}

int WorldModel::add_moving_body(const std::string& name, FrameId f, const Pose& X_FB,
                                const std::vector<Polyhedron>& pieces) {
  if (find_body(name) >= 0) throw std::invalid_argument("duplicate body name '" + name + "'");
  if (f < 0 || f >= static_cast<FrameId>(frame_names_.size())) {
    throw std::invalid_argument("body '" + name + "': unknown frame " + std::to_string(f));
  }
  if (pieces.empty()) throw std::invalid_argument("body '" + name + "' has no pieces");
  for (const auto& p : pieces) {
    if (!p.is_convex()) throw std::invalid_argument("body '" + name + "': a piece is not convex");
  }
  BodyModel b;
  b.name = name;
  b.shape = pieces.front();
  for (const auto& p : pieces) b.pieces.push_back(engine_.add_shape(p));
  b.placement = {f, X_FB};
  bodies_.push_back(std::move(b));
  return static_cast<int>(bodies_.size()) - 1;
}

}  // namespace teleprog::world
