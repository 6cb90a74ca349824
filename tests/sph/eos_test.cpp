// Tait EOS, seed Eq. (19): p(ρ0) = 0, monotone in ρ, the negative clamp, and B from c0
// (so that dp/dρ at ρ0 is c0²).
#include <gtest/gtest.h>

#include "sph/eos/tait.h"

namespace lumiflow::sph {
namespace {

TEST(TaitEos, ZeroAtRestDensity) {
  TaitEos eos;
  EXPECT_EQ(eos.pressure(1000.0), 0.0);
  eos.gamma = 3.0;
  EXPECT_EQ(eos.pressure(1000.0), 0.0);
}

TEST(TaitEos, MonotoneAndSeedValue) {
  TaitEos eos;  // seed 2D: B = stiffness 70, γ = 7
  eos.clamp_negative = false;
  double prev = eos.pressure(500.0);
  for (double rho = 501.0; rho < 2000.0; rho += 1.0) {
    const double p = eos.pressure(rho);
    EXPECT_GT(p, prev) << rho;
    prev = p;
  }
  EXPECT_NEAR(eos.pressure(1100.0), 70.0 * (std::pow(1.1, 7) - 1.0), 1e-10);
}

TEST(TaitEos, NegativePressureClampedOrKept) {
  TaitEos eos;
  EXPECT_EQ(eos.pressure(900.0), 0.0);  // seed: clamped
  eos.clamp_negative = false;
  EXPECT_NEAR(eos.pressure(900.0), 70.0 * (std::pow(0.9, 7) - 1.0), 1e-12);
  EXPECT_LT(eos.pressure(900.0), 0.0);
}

TEST(TaitEos, StiffnessFromSpeedOfSound) {
  TaitEos eos;
  eos.clamp_negative = false;
  eos.B = TaitEos::b_from_sound_speed(1000.0, 20.0, 7.0);
  EXPECT_DOUBLE_EQ(eos.B, 1000.0 * 400.0 / 7.0);
  EXPECT_NEAR(eos.sound_speed(), 20.0, 1e-12);
  const double d = 1e-3, dpdrho = (eos.pressure(1000.0 + d) - eos.pressure(1000.0 - d)) / (2 * d);
  EXPECT_NEAR(dpdrho, 400.0, 1e-4);  // c0² at ρ0
}

}  // namespace
}  // namespace lumiflow::sph
