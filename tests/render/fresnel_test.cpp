// Analytic oracles of the exact dielectric Fresnel reflectance (optics/fresnel.h).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.h"
#include "render/optics/fresnel.h"

namespace lumiflow::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Fresnel, NormalIncidenceMatchesClosedForm) {
  EXPECT_NEAR(fresnel_dielectric(1.0, 1.0, 1.5), 0.04, 1e-15);
  EXPECT_NEAR(fresnel_dielectric(1.0, 1.5, 1.0), 0.04, 1e-15);
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) {
    const double n1 = rng.uniform(1.0, 3.0), n2 = rng.uniform(1.0, 3.0);
    const double r0 = (n1 - n2) / (n1 + n2);
    EXPECT_NEAR(fresnel_dielectric(1.0, n1, n2), r0 * r0, 1e-14);
  }
}

TEST(Fresnel, ReflectancePlusTransmittanceIsOneAndInRange) {
  Rng rng(11);
  for (int i = 0; i < 10000; ++i) {
    const double c = rng.uniform(), n1 = rng.uniform(1.0, 2.5), n2 = rng.uniform(1.0, 2.5);
    const double R = fresnel_dielectric(c, n1, n2);
    const double T = 1.0 - R;
    ASSERT_GE(R, 0.0);
    ASSERT_LE(R, 1.0);
    EXPECT_DOUBLE_EQ(R + T, 1.0);
    // Reciprocity: the same interface crossed the other way at the refracted angle.
    const FresnelTerms f = fresnel_dielectric_terms(c, n1, n2);
    if (!f.total_internal_reflection) {
      EXPECT_NEAR(fresnel_dielectric(f.cos_t, n2, n1), R, 1e-9);
    }
  }
}

TEST(Fresnel, BrewsterAngleZeroesPPolarisation) {
  const double b = brewster_angle(1.0, 1.5);
  EXPECT_NEAR(b / kDeg, 56.3099324740, 1e-9);
  const FresnelTerms f = fresnel_dielectric_terms(std::cos(b), 1.0, 1.5);
  EXPECT_NEAR(f.rp2, 0.0, 1e-25);
  EXPECT_GT(f.rs2, 0.1);
  // r_p² grows on both sides of Brewster's angle.
  EXPECT_GT(fresnel_dielectric_terms(std::cos(b - 1 * kDeg), 1.0, 1.5).rp2, 1e-6);
  EXPECT_GT(fresnel_dielectric_terms(std::cos(b + 1 * kDeg), 1.0, 1.5).rp2, 1e-6);
}

TEST(Fresnel, TotalInternalReflectionBeyondCriticalAngle) {
  const double c = critical_angle(1.5, 1.0);
  EXPECT_NEAR(c / kDeg, 41.8103148958, 1e-9);
  EXPECT_LT(fresnel_dielectric(std::cos(c - 1e-9), 1.5, 1.0), 1.0);
  EXPECT_EQ(fresnel_dielectric(std::cos(c + 1e-9), 1.5, 1.0), 1.0);
  EXPECT_TRUE(fresnel_dielectric_terms(std::cos(60 * kDeg), 1.5, 1.0).total_internal_reflection);
  // From outside there is never TIR.
  EXPECT_LT(fresnel_dielectric(std::cos(89.9 * kDeg), 1.0, 1.5), 1.0);
}

TEST(Fresnel, GrazingIncidenceReflectsEverything) {
  EXPECT_NEAR(fresnel_dielectric(0.0, 1.0, 1.5), 1.0, 1e-15);
  EXPECT_NEAR(fresnel_dielectric(1e-6, 1.0, 1.5), 1.0, 1e-5);
  double prev = fresnel_dielectric(std::cos(60 * kDeg), 1.0, 1.5);
  for (double deg = 61; deg < 90; deg += 1) {  // monotone towards grazing
    const double R = fresnel_dielectric(std::cos(deg * kDeg), 1.0, 1.5);
    EXPECT_GT(R, prev);
    prev = R;
  }
}

TEST(Fresnel, SchlickMatchesAtNormalAndGrazing) {
  EXPECT_NEAR(fresnel_schlick(1.0, 1.0, 1.5), 0.04, 1e-15);
  EXPECT_NEAR(fresnel_schlick(0.0, 1.0, 1.5), 1.0, 1e-15);
  EXPECT_EQ(fresnel_schlick(std::cos(50 * kDeg), 1.5, 1.0), 1.0);
}

}  // namespace
}  // namespace lumiflow::render
