// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The profile functions of model/internal/profiles.h against values worked
// out by hand and against their own definitions (each derivative against
// finite differences of its position, each boundary condition at its
// boundary).

#include "model/internal/profiles.h"

#include <cmath>

#include "gtest/gtest.h"

namespace headeye {
namespace {

// Central difference of f at u with step h.
template <typename F>
double Slope(F f, double u, double h = 1e-6) {
  return (f(u + h) - f(u - h)) / (2 * h);
}

TEST(MinimumJerkTest, ValuesByHand) {
  EXPECT_EQ(MinimumJerk(-1.0), 0.0);
  EXPECT_EQ(MinimumJerk(0.0), 0.0);
  EXPECT_EQ(MinimumJerk(0.5), 0.5);
  EXPECT_EQ(MinimumJerk(1.0), 1.0);
  EXPECT_EQ(MinimumJerk(2.0), 1.0);
  // u = 1/4: 10/64 - 15/256 + 6/1024 = (160 - 60 + 6) / 1024.
  EXPECT_DOUBLE_EQ(MinimumJerk(0.25), 106.0 / 1024);
  EXPECT_DOUBLE_EQ(MinimumJerk(0.75), 1 - 106.0 / 1024);
  EXPECT_EQ(MinimumJerkVelocity(0.5), 1.875);
  EXPECT_EQ(MinimumJerkVelocity(0.0), 0.0);
  EXPECT_EQ(MinimumJerkVelocity(1.0), 0.0);
  EXPECT_EQ(MinimumJerkAcceleration(0.5), 0.0);
  // The largest acceleration, 10 / sqrt(3), at 1/2 - sqrt(3) / 6.
  EXPECT_NEAR(MinimumJerkAcceleration(0.5 - std::sqrt(3.0) / 6),
              10 / std::sqrt(3.0), 1e-12);
}

TEST(MinimumJerkTest, DerivativesMonotoneSymmetricNeverPastTheEnd) {
  double previous = 0;
  for (int k = 1; k < 1000; ++k) {
    const double u = k / 1000.0;
    EXPECT_NEAR(MinimumJerkVelocity(u), Slope(MinimumJerk, u), 1e-8) << u;
    EXPECT_NEAR(MinimumJerkAcceleration(u), Slope(MinimumJerkVelocity, u), 1e-6)
        << u;
    EXPECT_NEAR(MinimumJerk(1 - u), 1 - MinimumJerk(u), 1e-15) << u;
    EXPECT_GE(MinimumJerk(u), previous) << u;
    previous = MinimumJerk(u);
  }
  // Just below 1 the value stays at or below 1 in floating point.
  for (double u = 1 - 1e-3; u < 1; u = std::nextafter(u, 2.0) + 1e-9) {
    ASSERT_LE(MinimumJerk(u), 1.0) << u;
  }
}

TEST(SkewedMinimumJerkTest, HalfIsMinimumJerk) {
  for (int k = 0; k <= 100; ++k) {
    const double u = k / 100.0;
    EXPECT_NEAR(SkewedMinimumJerk(u, 0.5), MinimumJerk(u), 1e-15) << u;
    EXPECT_NEAR(SkewedMinimumJerkVelocity(u, 0.5), MinimumJerkVelocity(u),
                1e-14)
        << u;
  }
}

TEST(SkewedMinimumJerkTest, PeakAtTheSkewBoundaryConditions) {
  for (double skew : {1.0 / 3, 0.37, 0.45, 0.2}) {
    SCOPED_TRACE(skew);
    EXPECT_EQ(SkewedMinimumJerk(0.0, skew), 0.0);
    EXPECT_EQ(SkewedMinimumJerk(1.0, skew), 1.0);
    // At u = S: position S, velocity 15/8, acceleration 0 from both sides.
    EXPECT_NEAR(SkewedMinimumJerk(skew, skew), skew, 1e-15);
    EXPECT_EQ(SkewedMinimumJerkVelocity(skew, skew), 1.875);
    EXPECT_NEAR(SkewedMinimumJerkAcceleration(skew - 1e-9, skew), 0, 1e-6);
    EXPECT_NEAR(SkewedMinimumJerkAcceleration(skew + 1e-9, skew), 0, 1e-6);
    // Zero velocity and acceleration at the ends.
    EXPECT_NEAR(SkewedMinimumJerkVelocity(1e-9, skew), 0, 1e-15);
    EXPECT_NEAR(SkewedMinimumJerkVelocity(1 - 1e-9, skew), 0, 1e-15);
    EXPECT_NEAR(SkewedMinimumJerkAcceleration(1e-9, skew), 0, 1e-6);
    EXPECT_NEAR(SkewedMinimumJerkAcceleration(1 - 1e-9, skew), 0, 1e-6);
    // One peak, where the skew says; derivatives match the position.
    double best = 0, best_u = 0;
    for (int k = 1; k < 10000; ++k) {
      const double u = k / 10000.0;
      const auto p = [skew](double x) { return SkewedMinimumJerk(x, skew); };
      const auto v = [skew](double x) {
        return SkewedMinimumJerkVelocity(x, skew);
      };
      ASSERT_NEAR(SkewedMinimumJerkVelocity(u, skew), Slope(p, u), 1e-7) << u;
      // The third derivative steps at u = S: a looser match there.
      ASSERT_NEAR(SkewedMinimumJerkAcceleration(u, skew), Slope(v, u), 1e-3)
          << u;
      const double vel = SkewedMinimumJerkVelocity(u, skew);
      if (u < skew) {
        ASSERT_GE(SkewedMinimumJerkAcceleration(u, skew), 0) << u;
      } else if (u > skew) {
        ASSERT_LE(SkewedMinimumJerkAcceleration(u, skew), 0) << u;
      }
      if (vel > best) {
        best = vel;
        best_u = u;
      }
    }
    EXPECT_NEAR(best_u, skew, 1e-4);
  }
}

TEST(MainSequenceTest, ValuesByHand) {
  EXPECT_DOUBLE_EQ(MainSequenceDurationS(0), 0.021);
  EXPECT_DOUBLE_EQ(MainSequenceDurationS(10), 0.043);
  EXPECT_DOUBLE_EQ(MainSequenceDurationS(40), 0.109);
  EXPECT_DOUBLE_EQ(MainSequencePeakVelocityDegS(14), 700 * (1 - std::exp(-1)));
  EXPECT_EQ(MainSequencePeakVelocityDegS(0), 0);
}

TEST(SaccadeSkewTest, FromNearlySymmetricToAThird) {
  const double shortest = 1.15 * 0.021;
  EXPECT_DOUBLE_EQ(SaccadeSkew(shortest), 0.45);
  EXPECT_DOUBLE_EQ(SaccadeSkew(0.0), 0.45);  // Below the shortest: 0.45.
  EXPECT_DOUBLE_EQ(SaccadeSkew(shortest + 0.04),
                   1.0 / 3 + (0.45 - 1.0 / 3) * std::exp(-1));
  EXPECT_NEAR(SaccadeSkew(1.0), 1.0 / 3, 1e-10);
  for (double d = 0.02; d < 0.5; d += 0.01) {
    EXPECT_LT(SaccadeSkew(d + 0.01), SaccadeSkew(d)) << d;
  }
}

TEST(SoftLimitTest, IdentityInsideLimitBeyondC1Between) {
  const double limit = 50, width = 5;
  // Identity inside the band's inner edge, exactly.
  for (double x : {0.0, 1.0, -17.25, 44.999, 45.0, -45.0}) {
    EXPECT_EQ(SoftLimit(x, limit, width), x) << x;
  }
  // The limit beyond the outer edge.
  for (double x : {55.0, 60.0, 1e9}) {
    EXPECT_EQ(SoftLimit(x, limit, width), limit) << x;
    EXPECT_EQ(SoftLimit(-x, limit, width), -limit) << x;
  }
  // In the middle of the band: 50 - 5^2 / 20 = 48.75.
  EXPECT_EQ(SoftLimit(50, limit, width), 48.75);
  EXPECT_EQ(SoftLimitSlope(50, limit, width), 0.5);
  // Never past the limit, monotone, slope continuous across both edges.
  double previous = -1e9;
  for (double x = 30; x < 70; x += 0.001) {
    const double y = SoftLimit(x, limit, width);
    ASSERT_LE(y, limit);
    ASSERT_LE(y, x);
    ASSERT_GE(y, previous);
    previous = y;
    const auto f = [&](double z) { return SoftLimit(z, limit, width); };
    ASSERT_NEAR(SoftLimitSlope(x, limit, width), Slope(f, x, 1e-7), 1e-5) << x;
  }
  for (double edge : {45.0, 55.0}) {
    const auto f = [&](double z) { return SoftLimit(z, limit, width); };
    const double left = (f(edge) - f(edge - 1e-7)) / 1e-7;
    const double right = (f(edge + 1e-7) - f(edge)) / 1e-7;
    EXPECT_NEAR(left, right, 1e-6) << edge;
  }
  // Width 0 is the hard clamp.
  EXPECT_EQ(SoftLimit(49.0, limit, 0), 49.0);
  EXPECT_EQ(SoftLimit(51.0, limit, 0), 50.0);
  EXPECT_EQ(SoftLimit(-51.0, limit, 0), -50.0);
}

TEST(SoftLimitTest, WidthFallsToZeroWithTheRemainingTravel) {
  EXPECT_EQ(SoftLimitWidth(0, 5, 2.5), 0);
  EXPECT_DOUBLE_EQ(SoftLimitWidth(2.5, 5, 2.5), 2.5);
  EXPECT_NEAR(SoftLimitWidth(1e6, 5, 2.5), 5, 1e-4);
  // Near 0, in proportion: w ~ (w0 / R0) R.
  EXPECT_NEAR(SoftLimitWidth(1e-6, 5, 2.5), 2e-6, 1e-11);
}

TEST(MinimumJerkFromStateTest, BoundaryConditions) {
  struct Case {
    double p0, v0, a0, p1, t;
  };
  for (const Case& c :
       {Case{0, 0, 0, 30, 0.5}, Case{10, 200, 0, 25, 0.2},
        Case{-5, -300, 4000, 40, 0.35}, Case{12, 50, -1000, 12, 0.1}}) {
    const Quintic q = MinimumJerkFromState(c.p0, c.v0, c.a0, c.p1, c.t);
    EXPECT_NEAR(q.Position(0), c.p0, 1e-12);
    EXPECT_NEAR(q.Velocity(0), c.v0, 1e-12);
    EXPECT_NEAR(q.Acceleration(0), c.a0, 1e-9);
    EXPECT_NEAR(q.Position(c.t), c.p1, 1e-9);
    EXPECT_NEAR(q.Velocity(c.t), 0, 1e-7);
    EXPECT_NEAR(q.Acceleration(c.t), 0, 1e-5);
    for (double tau = 0.01; tau < c.t; tau += 0.01) {
      const auto p = [&](double x) { return q.Position(x); };
      const auto v = [&](double x) { return q.Velocity(x); };
      EXPECT_NEAR(q.Velocity(tau), Slope(p, tau, 1e-6), 1e-4);
      EXPECT_NEAR(q.Acceleration(tau), Slope(v, tau, 1e-6), 1e-2);
    }
  }
  // From rest it is MinimumJerk scaled.
  const Quintic rest = MinimumJerkFromState(0, 0, 0, 30, 0.5);
  for (double tau = 0; tau <= 0.5; tau += 0.05) {
    EXPECT_NEAR(rest.Position(tau), 30 * MinimumJerk(tau / 0.5), 1e-12);
  }
}

}  // namespace
}  // namespace headeye
