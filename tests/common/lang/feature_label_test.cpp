#include "common/lang/feature_label.h"
#include "common/lang/parser.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace teleprog::lang {
namespace {

TEST(FeatureLabel, NamesAnObjectsFeatureAsObjectDotFeature) {
  EXPECT_EQ(feature_label("peg", Feature::kPegTip), "peg.tip");
  EXPECT_EQ(feature_label("block", Feature::kGraspSide1), "block.side1");
  EXPECT_EQ(feature_label("block_2", Feature::kGraspSide2), "block_2.side2");
}

TEST(FeatureLabel, TheLabelsParseAsGraspAndInsertArguments) {
  const std::string text = "Grasp (" + feature_label("peg", Feature::kGraspSide1) + ", " +
                           feature_label("peg", Feature::kGraspSide2) + ")\nInsert (" +
                           feature_label("peg", Feature::kPegTip) + ", fixture.hole; <0, 0, -1>; 0.02, 0.001; F_push)\n";
  const ParseResult r = parse(text, "labels.tp");
  EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : format(r.diagnostics.front()));
}

TEST(FeatureLabel, AnObjectNameALabelCannotHoldIsRejectedNamingIt) {
  EXPECT_THROW(feature_label("", Feature::kPegTip), std::invalid_argument);
  try {
    feature_label("my peg", Feature::kPegTip);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'my peg'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teleprog::lang
