#pragma once
// What the station hands the command generator at each world step: a Sample (the station ->
// generator boundary). Everything in it is in the robot base B, the language's KB (contact.h
// has the frame letters): the station turns its world's W quantities into B with X_BW.
//
//   Sample s;
//   s.t_s = t_s;
//   s.X_BE = X_BW * X_WE;                      // the wrist (E = T6) in B
//   for (const auto& c : step.contacts) s.contacts.push_back(contact_in_base(c, X_BW));

#include "operator_station/cmdgen/contact.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace teleprog::cmdgen {

/// The elementary motion classes of seed §6.1 as the operator selected them (the station maps
/// filter::Mode onto this: push_align -> kPivot).
enum class MotionMode : std::uint8_t {
  kFree,                   ///< §6.2 general motion (t, r)
  kFreeFrozenOrientation,  ///< §6.2 (t, 0)
  kFreeFrozenPosition,     ///< §6.2 (0, r)
  kFreeze,                 ///< §6.3.5 no motion
  kSlide,                  ///< §6.3.6-6.3.7
  kPivot,                  ///< §6.3.8-6.3.9
  kPush,                   ///< §6.4
};
const char* to_string(MotionMode mode);

/// A gripper event of the operator at this sample (after the sample's motion).
struct GripperEvent {
  enum class Kind : std::uint8_t { kGrasp, kRelease };
  Kind kind = Kind::kGrasp;
  std::string feature1;  ///< Grasp: world-model feature label touched by finger 1 ("peg.side1")
  std::string feature2;  ///< Grasp: feature touched by finger 2
};

/// A request for the high-level Insert procedure (§8) gathered at this sample.
struct InsertRequest {
  std::string peg;   ///< feature label of the held peg, e.g. "peg.tip"
  std::string hole;  ///< feature label of the hole
  /// Insertion direction in B (normalised by the remote), non-zero. No default: which way is
  /// down in B depends on how the robot is mounted (X_BW).
  Vector3 axis_B = Vector3::Zero();
  double depth_m = 0.0;      ///< > 0
  double clearance_m = 0.0;  ///< > 0
};

/// Pushing state at a sample in kPush mode (filter::PushState): the pushing contact, in B.
struct PushContact {
  Vector3 p_B = Vector3::Zero();     ///< pushing contact point (feature centroid), B [m]
  Vector3 n_p_B = Vector3::UnitX();  ///< pushing contact normal, from the pushed object to MO, B
};

/// One world step of the station (the recorded history is a sequence of these).
struct Sample {
  double t_s = 0.0;               ///< mission time [s], strictly increasing
  Pose X_BE = Pose::Identity();   ///< achieved pose of E (the wrist, T6) in B after the step
  MotionMode mode = MotionMode::kFree;
  /// Wanted contacts after the step (world::StepResult::contacts, in B: contact_in_base). While
  /// pushing: the contacts of the pushed object (it is rigidly attached to E).
  std::vector<Contact> contacts;
  std::optional<PushContact> push;      ///< required in kPush mode
  std::optional<GripperEvent> gripper;  ///< at most one per sample
  std::optional<InsertRequest> insert;
};

}  // namespace teleprog::cmdgen
