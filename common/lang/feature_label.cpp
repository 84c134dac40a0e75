#include "common/lang/feature_label.h"

#include <cctype>
#include <stdexcept>

namespace teleprog::lang {
namespace {

const char* suffix(Feature f) {
  switch (f) {
    case Feature::kGraspSide1: return "side1";
    case Feature::kGraspSide2: return "side2";
    case Feature::kPegTip: return "tip";
  }
  return "?";
}

}  // namespace

std::string feature_label(const std::string& object, Feature feature) {
  if (object.empty()) throw std::invalid_argument("feature_label: empty object name");
  for (const char c : object) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.') {
      throw std::invalid_argument("feature_label: object name '" + object + "' holds '" + std::string(1, c) +
                                  "', which a label cannot");
    }
  }
  return object + "." + suffix(feature);
}

}  // namespace teleprog::lang
