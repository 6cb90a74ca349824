// Oracles of reflect and refract (optics/reflect_refract.h) for random directions and IORs.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "render/optics/fresnel.h"
#include "render/optics/reflect_refract.h"
#include "render/sampling/sampling.h"

namespace lumiflow::render {
namespace {

Vec3 random_unit(Rng& rng) {
  const double z = rng.uniform(-1.0, 1.0), phi = 2 * kPi * rng.uniform();
  const double r = std::sqrt(1 - z * z);
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// A unit normal and an incident direction with d·n < 0.
void random_pair(Rng& rng, Vec3& n, Vec3& d) {
  n = random_unit(rng);
  do d = random_unit(rng); while (dot(d, n) >= -1e-3);
}

TEST(Reflect, AngleInEqualsAngleOutAndNormPreserved) {
  Rng rng(1);
  for (int i = 0; i < 10000; ++i) {
    Vec3 n, d;
    random_pair(rng, n, d);
    const Vec3 r = reflect(d, n);
    EXPECT_NEAR(length(r), 1.0, 1e-14);
    EXPECT_NEAR(dot(r, n), -dot(d, n), 1e-14);                          // angle in = angle out
    EXPECT_NEAR(dot(cross(d, n), r), 0.0, 1e-13);                       // in the plane of incidence
    EXPECT_NEAR(length(reflect(r, n) - d), 0.0, 1e-13);                 // an involution
  }
}

TEST(Refract, SnellsLawForRandomDirectionsAndIors) {
  Rng rng(2);
  int refracted = 0;
  for (int i = 0; i < 20000; ++i) {
    Vec3 n, d;
    random_pair(rng, n, d);
    const double n1 = rng.uniform(1.0, 2.5), n2 = rng.uniform(1.0, 2.5);
    const auto t = refract(d, n, n1, n2);
    const double sin_i = length(cross(d, n));
    if (!t) {
      EXPECT_GE(n1 / n2 * sin_i, 1.0 - 1e-12);
      continue;
    }
    ++refracted;
    EXPECT_NEAR(length(*t), 1.0, 1e-12);
    EXPECT_LT(dot(*t, n), 0.0);                                         // crosses the interface
    EXPECT_NEAR(n1 * sin_i, n2 * length(cross(*t, n)), 1e-12);          // Snell
    EXPECT_NEAR(dot(cross(d, n), *t), 0.0, 1e-12);                      // coplanar
  }
  EXPECT_GT(refracted, 10000);
}

TEST(Refract, ReversibilityReturnsTheIncidentDirection) {
  Rng rng(3);
  for (int i = 0; i < 10000; ++i) {
    Vec3 n, d;
    random_pair(rng, n, d);
    const double n1 = rng.uniform(1.0, 2.5), n2 = rng.uniform(1.0, 2.5);
    const auto t = refract(d, n, n1, n2);
    if (!t) continue;
    // Travel back: the reversed transmitted ray, on the other side (normal −n).
    const auto back = refract(-*t, -n, n2, n1);
    ASSERT_TRUE(back.has_value());
    EXPECT_NEAR(length(*back + d), 0.0, 1e-10);
  }
}

TEST(Refract, TotalInternalReflectionExactlyBeyondTheCriticalAngle) {
  const Vec3 n{0.0, 0.0, 1.0};
  const double crit = critical_angle(1.5, 1.0);
  for (double off : {-1e-7, 1e-7}) {
    const double th = crit + off;
    const Vec3 d{std::sin(th), 0.0, -std::cos(th)};
    EXPECT_EQ(refract(d, n, 1.5, 1.0).has_value(), off < 0) << off;
  }
  // Grazing exit just below the critical angle; from the thin side never TIR.
  EXPECT_TRUE(refract(Vec3{std::sin(1.5), 0.0, -std::cos(1.5)}, n, 1.0, 1.5).has_value());
  // Normal incidence goes straight through.
  EXPECT_NEAR(length(*refract(Vec3{0.0, 0.0, -1.0}, n, 1.0, 1.5) - Vec3{0.0, 0.0, -1.0}), 0.0, 1e-15);
}

}  // namespace
}  // namespace lumiflow::render
