#pragma once
// Labels of world-model features in commands (docs/command_language.md, "Feature labels"): a
// feature of an object is named `<object>.<feature>`, e.g. `peg.side1`. Grasp names the two faces
// the fingers close on (finger 1 on side1, finger 2 on side2), Insert the peg's leading end (tip).
// The station writes these labels and the workcell reads them, so the convention lives here once.

#include <string>

namespace teleprog::lang {

enum class Feature : unsigned char {
  kGraspSide1,  ///< the face finger 1 closes on ("side1")
  kGraspSide2,  ///< the face finger 2 closes on ("side2")
  kPegTip,      ///< the held object's leading end in an insertion ("tip")
};

/// "<object>.<feature>", e.g. feature_label("peg", Feature::kPegTip) == "peg.tip".
/// @throws std::invalid_argument when object is empty or holds a character a label cannot
/// (anything but letters, digits, '_' and '.').
std::string feature_label(const std::string& object, Feature feature);

}  // namespace teleprog::lang
