// The rule of the adaptive skin (dem/adaptive_skin.hpp), on plain numbers: the skin it
// picks against a brute-force minimum of the cost model, its bounds, its smoothing,
// and its convergence in a model world whose fastest disk moves at a fixed speed.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/adaptive_skin.hpp"

namespace gouge::dem {
namespace {

constexpr double beta = rebuild_cost_in_pair_steps;

// Cost per disk and step, in listed-pair steps, of skin δ: s δ pairs plus β per
// rebuild, one every δ / (2 u) steps.
double cost(double skin, double u, double s) { return s * skin + beta * 2 * u / skin; }

TEST(AdaptiveSkin, PicksTheSkinOfLeastCost) {
  for (const double u : {1e-6, 1e-5, 1e-4, 1e-3})
    for (const double s : {1.0, 3.0, 8.0}) {
      double best = 0, least = 1e300;  // brute force over a fine logarithmic grid
      for (double d = 1e-4; d < 10; d *= 1.0001)
        if (cost(d, u, s) < least) {
          least = cost(d, u, s);
          best = d;
        }
      // The last list had about that skin (within the factor 2 the rule may move) and
      // lasted the steps that u gives it.
      const double last = 0.7 * best;
      double rate = 0;
      const auto steps = static_cast<std::int64_t>(std::llround(0.5 * last / u));
      const double u_seen = 0.5 * last / static_cast<double>(steps);
      const double got = next_skin({last, steps, s}, rate, 1e-6, 100);
      EXPECT_NEAR(rate, u_seen, 1e-12 * u_seen);
      EXPECT_NEAR(got, best * std::sqrt(u_seen / u), 2e-4 * best) << "u " << u << " s " << s;
    }
}

TEST(AdaptiveSkin, MovesAtMostAFactorTwoAndStaysInItsRange) {
  double rate = 0;
  // A list that lasted one step wants a much larger skin: twice the last one.
  EXPECT_DOUBLE_EQ(next_skin({0.1, 1, 2.0}, rate, 0.005, 0.5), 0.2);
  rate = 0;
  // One that lasted 10^9 steps wants a much smaller one: half the last one.
  EXPECT_DOUBLE_EQ(next_skin({0.1, 1000000000, 2.0}, rate, 0.005, 0.5), 0.05);
  rate = 0;
  EXPECT_DOUBLE_EQ(next_skin({0.4, 1, 2.0}, rate, 0.005, 0.5), 0.5);  // the maximum
  rate = 0;
  EXPECT_DOUBLE_EQ(next_skin({0.008, 1000000000, 2.0}, rate, 0.005, 0.5), 0.005);  // the minimum
  rate = 0;
  // No pair with a gap in [δ/2, δ): more skin costs nothing.
  EXPECT_DOUBLE_EQ(next_skin({0.1, 100, 0.0}, rate, 0.005, 0.5), 0.2);
  rate = 0;
  EXPECT_DOUBLE_EQ(next_skin({0.1, 0, 2.0}, rate, 0.005, 0.5), 0.2);  // a zero interval counts as one step
}

TEST(AdaptiveSkin, OneOddIntervalMovesTheRateByItsWeightOnly) {
  double rate = 1e-4;
  // An interval that gives ten times the rate: the geometric mean with weight 0.3.
  next_skin({0.1, 50, 2.0}, rate, 0.005, 0.5);
  EXPECT_NEAR(rate, 1e-4 * std::pow(10.0, 0.3), 1e-12);
}

// A model world: the fastest disk moves u per step, so a list of skin δ lasts
// ceil(δ / (2 u)) steps, and the list gains s pairs per disk per unit of skin. From a
// skin 20 times too large or too small, the rule settles within 2 % of δ*.
TEST(AdaptiveSkin, SettlesAtTheOptimumOfABallisticWorld) {
  const double u = 2e-5, s = 4.0, optimum = std::sqrt(2 * beta * u / s);
  for (const double start : {20 * optimum, optimum / 20}) {
    double skin = start, rate = 0;
    for (int build = 0; build < 30; ++build) {
      const auto steps = static_cast<std::int64_t>(std::ceil(0.5 * skin / u));
      skin = next_skin({skin, steps, s}, rate, 1e-4, 10);
    }
    EXPECT_NEAR(skin, optimum, 0.02 * optimum) << "from " << start;
  }
}

}  // namespace
}  // namespace gouge::dem
