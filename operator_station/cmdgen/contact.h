#pragma once
// The contacts the command generator works with, and the frames it works in.
//
// Every number a command carries is in the robot base B, the language's KB (docs/
// command_language.md): the station's world is in W, so the station hands the generator its
// samples in B (X_BE, contacts, push contact, insertion axis), and the generator states
// everything in B. Frame letters in cmdgen:
//   W  the world of the station's model (world::Contact is in W and stays so)
//   B  the robot base (DH frame 0), the language's KB
//   E  the slave end effector the commands move: the wrist, DH frame 6, the language's T6;
//      WST is E at the start of a motion
//   T  a task frame (§8.2), built by the generator and sent with CreateFrame
// Where a rule of the generator prefers a direction of the world (the supporting surface is the
// one most opposed to gravity, -z_W), it takes W's axes in B from R_BW.
//
//   const Pose X_BW = X_WB.inverse();
//   for (const world::Contact& c : step.contacts) sample.contacts.push_back(contact_in_base(c, X_BW));

#include "common/geometry/pose.h"
#include "operator_station/world/contact.h"

namespace teleprog::cmdgen {

using geometry::Matrix3;
using geometry::Pose;
using geometry::Vector3;

/// An elementary contact of the station's world (world::Contact, §5.5-5.6) expressed in B.
struct Contact {
  world::Feature f1;  ///< MO feature
  world::Feature f2;  ///< environment feature
  world::ContactType type = world::ContactType::vertex_face;
  Vector3 p_B = Vector3::Zero();    ///< contact point (centroid of the contact feature), B [m]
  Vector3 n_B = Vector3::UnitZ();   ///< constraint normal (§6.3.2), unit, towards MO, B
  Vector3 e_B = Vector3::Zero();    ///< edge direction (unit) when an edge is involved, else 0
};

/// The world's contact (in W) re-expressed in B: the point moved by X_BW, the directions turned
/// by its rotation. Features and type are kept.
Contact contact_in_base(const world::Contact& contact_W, const Pose& X_BW);

}  // namespace teleprog::cmdgen
