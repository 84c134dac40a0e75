// The search for the contact coefficient t over synthetic pairs with linear gaps
// g_i(s) = c_i - k_i s (threshold 0): a good prediction is accepted at once and names the pair
// that limits it; without one the bracket is bisected down to the crossing; with no crossing the
// whole motion is applied; out of iterations the closest pair is named.
#include "operator_station/world/detail/bisection.h"

#include <gtest/gtest.h>

#include <limits>
#include <vector>

namespace teleprog::world::detail {
namespace {

constexpr double kPenetration = 1e-9, kContact = 1e-7;  // the World's tolerances

struct LinearGaps {
  enum class Prediction { exact, none, creep };
  std::vector<double> c, k;
  Prediction prediction = Prediction::exact;
  std::vector<double> at_lo, at_hi, at_try;  // gaps at the bracket's ends and at the trial
  int trials = 0;

  LinearGaps(std::vector<double> c_, std::vector<double> k_, Prediction p) : c(c_), k(k_), prediction(p) {
    at_lo = c;
    at_hi = at_try = std::vector<double>(c.size(), 0.0);
  }
  double gap(std::size_t i, double s) const { return c[i] - k[i] * s; }

  double propose(double s_lo, double s_hi, bool, int* limiting) const {
    if (prediction == Prediction::none) return s_hi;
    if (prediction == Prediction::creep) return s_lo + 0.1 * (s_hi - s_lo);
    double best = s_hi;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (k[i] <= 0) continue;
      const double root = c[i] / k[i];
      if (root > s_lo && root < best) best = root, *limiting = static_cast<int>(i);
    }
    return best;
  }
  bool try_at(double s, int* worst) {
    ++trials;
    bool ok = true;
    double worst_gap = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < c.size(); ++i) {
      at_try[i] = gap(i, s);
      if (at_try[i] < -kPenetration && at_try[i] < worst_gap) worst_gap = at_try[i], *worst = static_cast<int>(i), ok = false;
    }
    return ok;
  }
  void keep_lo() { at_lo = at_try; }
  void keep_hi() { at_hi = at_try; }
  bool at_contact(int i) const { return at_lo[static_cast<std::size_t>(i)] <= kContact; }
  int closest() const {
    int best = -1;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (best < 0 || at_lo[i] < at_lo[static_cast<std::size_t>(best)]) best = static_cast<int>(i);
    }
    return best;
  }
};

TEST(ContactFractionSearch, AGoodPredictionIsAcceptedAtOnceAndNamesThePairThatLimitsIt) {
  LinearGaps p({0.8, 0.5}, {1.0, 1.0}, LinearGaps::Prediction::exact);  // crossings at 0.8 and 0.5
  const ContactFraction t = search_contact_fraction(p, 60);
  EXPECT_DOUBLE_EQ(t.s, 0.5);
  EXPECT_EQ(t.blocking, 1);
  EXPECT_EQ(p.trials, 1);
}

TEST(ContactFractionSearch, WithoutAPredictionTheBracketIsBisectedDownToTheCrossing) {
  LinearGaps p({0.3}, {1.0}, LinearGaps::Prediction::none);
  const ContactFraction t = search_contact_fraction(p, 60);
  EXPECT_LE(t.s, 0.3 + kPenetration);  // feasible
  EXPECT_GT(t.s, 0.3 - 1e-12);         // bisected to 1e-13
  EXPECT_EQ(t.blocking, 0);            // the pair found infeasible
  EXPECT_GT(p.trials, 40);
}

TEST(ContactFractionSearch, WithNoCrossingTheWholeMotionIsApplied) {
  LinearGaps p({2.0, 0.5}, {1.0, -1.0}, LinearGaps::Prediction::exact);
  const ContactFraction t = search_contact_fraction(p, 60);
  EXPECT_EQ(t.s, 1.0);
  EXPECT_EQ(t.blocking, -1);
}

TEST(ContactFractionSearch, OutOfIterationsTheClosestPairIsNamed) {
  // Predictions that creep a tenth of the way each time never reach the crossing at 0.9 in 3.
  LinearGaps p({0.9, 1.5}, {1.0, 1.0}, LinearGaps::Prediction::creep);
  const ContactFraction t = search_contact_fraction(p, 3);
  EXPECT_NEAR(t.s, 1 - 0.9 * 0.9 * 0.9, 1e-15);
  EXPECT_EQ(t.blocking, 0);
  EXPECT_EQ(p.trials, 3);
}

}  // namespace
}  // namespace teleprog::world::detail
