// The steady-state test of `asmesh simulate --steady` (tools/asmesh/steady.hpp)
// on synthetic histories.
#include <gtest/gtest.h>

#include <cmath>

#include "../../tools/asmesh/steady.hpp"

namespace {

using asmcli::scaled_ellipsoid;
using asmcli::SteadyMonitor;
using asmcli::window_rate;

// An ellipsoid with semi-axes (l, b, w) whose major axis lies in the x-y
// plane at `angle` (radians) from x, the third axis along z.
std::array<double, 6> ellipsoid(double l, double b, double w, double angle) {
  const double a[3] = {l, b, w};
  const double c = std::cos(angle), s = std::sin(angle);
  const double e[3][3] = {{c, -s, 0}, {s, c, 0}, {0, 0, 1}};
  return scaled_ellipsoid(a, e);
}

TEST(CliSteady, WindowRateNeedsAFullWindow) {
  std::vector<double> t, d;
  for (int i = 0; i <= 40; ++i) {
    t.push_back(0.05 * i);
    d.push_back(0.5 + 1e-3 * t.back());
  }
  EXPECT_TRUE(std::isinf(window_rate(t, d, 3.0)));  // run shorter than W
  EXPECT_NEAR(window_rate(t, d, 1.0), 1e-3, 1e-12);
  EXPECT_TRUE(std::isinf(window_rate(t, d, 0.4)));  // halves of 4-5 samples
}

// Near a slow turning point D is flat while the drop keeps turning (Fig. 3a
// at alpha 0.2, docs/validation.md section 6: D 0.8346 at its maximum, the
// angle falling by 0.035 deg per unit time): the D-only test fires, the
// shape test does not.
TEST(CliSteady, TurningDropIsNotSteadyAtAFlatMaximumOfD) {
  const double tol = 2e-4, window = 4.0;
  SteadyMonitor m(window);
  std::vector<double> t, d;
  double rate = 0;
  for (int i = 0; i <= 3300; ++i) {
    const double ti = 0.01 * i;
    const double di = 0.8346 - 1e-7 * std::pow(ti - 31.0, 4);
    t.push_back(ti);
    d.push_back(di);
    const double angle = 0.0232 - 6e-4 * (ti - 31.0);
    rate = m.add(ti, di, ellipsoid(4.98, 0.449, 0.465, angle));
  }
  EXPECT_LT(window_rate(t, d, window), tol);  // the old test: "steady"
  EXPECT_LT(m.deformation_rate(), tol);
  EXPECT_GT(rate, 5 * tol);  // rotation 6e-4 times (L - B) / mean
}

TEST(CliSteady, SteadyShapeWithNoiseIsSteady) {
  SteadyMonitor m(2.0);
  double rate = 0;
  for (int i = 0; i <= 400; ++i) {
    const double ti = 0.01 * i;
    const double noise = 1e-6 * std::sin(37.0 * i);
    rate = m.add(ti, 0.35 + noise, ellipsoid(1.4 + noise, 0.72, 0.9, 0.45 + noise));
    if (ti < 1.99) {
      EXPECT_TRUE(std::isinf(rate)) << ti;
    }
  }
  EXPECT_LT(rate, 1e-5);
}

// A sphere's principal axes are arbitrary and change from sample to sample;
// the tensor does not see that.
TEST(CliSteady, SphereWithArbitraryAxesIsSteady) {
  SteadyMonitor m(1.0);
  double rate = 0;
  for (int i = 0; i <= 300; ++i) {
    const double r = 1.0 + 1e-9 * (i % 3);
    rate = m.add(0.01 * i, 0.0, ellipsoid(r, 1.0, 1.0, 1.3 * i));
  }
  EXPECT_LT(rate, 1e-6);
}

// The history is trimmed to about twice the window: a long run gives the
// same rates as the full history would.
TEST(CliSteady, LongRunKeepsTheRatesOfTheFullHistory) {
  SteadyMonitor m(1.0);
  std::vector<double> t, d;
  double rate = 0;
  for (int i = 0; i <= 20000; ++i) {
    const double ti = 0.01 * i;
    const double di = 0.5 + 1e-3 * std::sin(0.3 * ti);
    t.push_back(ti);
    d.push_back(di);
    rate = m.add(ti, di, ellipsoid(1.2, 0.8, 0.9, 0.3));
    if (i % 997 == 0 && ti > 1.0) {
      EXPECT_DOUBLE_EQ(rate, window_rate(t, d, 1.0)) << ti;
    }
  }
  EXPECT_DOUBLE_EQ(rate, window_rate(t, d, 1.0));
}

TEST(CliSteady, StretchingDropIsNotSteady) {
  SteadyMonitor m(2.0);
  double rate = 0;
  for (int i = 0; i <= 400; ++i) {
    const double ti = 0.01 * i;
    rate = m.add(ti, 0.5, ellipsoid(2.0 + 1e-3 * ti, 0.6, 0.7, 0.25));  // L grows, D constant
  }
  EXPECT_GT(rate, 2e-4);
  EXPECT_LT(m.deformation_rate(), 1e-12);
}

}  // namespace
