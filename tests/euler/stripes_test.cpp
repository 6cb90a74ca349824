// The period-2 stripe oracle: the seed's plate scene (100 × 100, plate row 50) run to step 110,
// past the onset of the stripes (from about step 70 the share of the Nyquist mode in the
// vertical velocity under the plate grew to 5e-2 with the framework's cubic), with every
// velocity scheme and back-trace. The largest Nyquist share of v in the layer under the plate
// (smoke/stripes.h) with the monotone cubic density must stay within kStripeFactor of the same
// scheme's run with linear density, which has no stripes (README.md#period-2-stripes). The
// framework's unmodified cubic, kept as "framework_cubic", shows that the measure sees them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "euler/smoke/smoke_solver.h"
#include "euler/smoke/stripes.h"

namespace lumiflow::euler {
namespace {

// Measured after the fix at dt = 0.01: at most 13.4 (semi-Lagrangian, Euler back-trace);
// with the framework's cubic 7.5 (MacCormack, RK2) to 15,400 (the seed's combination).
constexpr double kStripeFactor = 20.0;
constexpr double kFrameworkStripeFactor = 1000.0;  // the seed's combination: 15,400 measured
constexpr int kStripeSteps = 110;

double largest_stripe_share(const AdvectionParams& adv, Interpolation scalars) {
  const Scene<2> scene = seed_scene<2>({100, 100});
  SmokeParams p;
  p.advection = adv;
  p.scalar_interpolation = scalars;
  SmokeSolver<2> solver(scene, p);
  const SampleBox<2> layer = stripe_layer(scene);
  double worst = 0.0;
  for (int s = 0; s < kStripeSteps; ++s) {
    solver.step();
    worst = std::max(worst, stripe_energy(solver.grid(), layer).velocity[1]);
  }
  return worst;
}

TEST(Stripes, LayerUnderThePlateMatchesTheLinearRun) {
  const std::pair<const char*, AdvectionParams> schemes[] = {
      {"semi_lagrangian euler (the seed's)", {AdvectionScheme::SemiLagrangian, Backtrace::Euler}},
      {"semi_lagrangian rk2", {AdvectionScheme::SemiLagrangian, Backtrace::Rk2}},
      {"maccormack euler", {AdvectionScheme::MacCormack, Backtrace::Euler}},
      {"maccormack rk2", {AdvectionScheme::MacCormack, Backtrace::Rk2}},
      {"bfecc euler", {AdvectionScheme::Bfecc, Backtrace::Euler}},
      {"bfecc rk2", {AdvectionScheme::Bfecc, Backtrace::Rk2}},
  };
  for (const auto& [name, adv] : schemes) {
    const double cubic = largest_stripe_share(adv, Interpolation::MonotoneCubic);
    const double linear = largest_stripe_share(adv, Interpolation::Linear);
    std::printf("%-36s largest Nyquist share of v: cubic %.3e, linear %.3e, ratio %.3g\n", name, cubic, linear,
                cubic / linear);
    EXPECT_LE(cubic, kStripeFactor * linear) << name;
    EXPECT_GT(linear, 0.0) << name;  // the measure sees the flow
  }
}

TEST(Stripes, FrameworkCubicShowsThem) {
  const AdvectionParams seed;  // semi-Lagrangian, Euler back-trace
  const double framework = largest_stripe_share(seed, Interpolation::FrameworkCubic);
  const double linear = largest_stripe_share(seed, Interpolation::Linear);
  std::printf("framework cubic: largest Nyquist share of v %.3e, linear %.3e, ratio %.3g\n", framework, linear,
              framework / linear);
  EXPECT_GT(framework, kFrameworkStripeFactor * linear);
  EXPECT_GT(framework, 1e-2);  // stripes visible in the density images
}

// The layer of the seed's scenes: under the right half of the 2D plate and one column past its
// end; under the 3D cube, x from its middle.
TEST(Stripes, LayerOfTheSeedScenes) {
  const SampleBox<2> plate = stripe_layer(seed_scene<2>({100, 100}));
  EXPECT_EQ(plate.lo, (IVec<2>{50, 42}));
  EXPECT_EQ(plate.hi, (IVec<2>{76, 50}));
  const SampleBox<3> cube = stripe_layer(seed_scene<3>({12, 36, 36}));
  EXPECT_EQ(cube.lo, (IVec<3>{6, 16, 8}));
  EXPECT_EQ(cube.hi, (IVec<3>{10, 21, 16}));
  const SampleBox<2> none = stripe_layer(seed_scene<2>({100, 100}, 0.5, false));
  EXPECT_EQ(none.lo, none.hi);
}

}  // namespace
}  // namespace lumiflow::euler
