// Oracle for the incompressible solvers' pass over the neighbour rows (PairGradients::build):
// in one pass it forms the pair gradients ∇W_ij, the density and the stiffness denominators,
// and each must be the same bits as the separate computations it replaces, on a jittered
// tank with wall particles after a few steps of motion (2D and 3D, 1 and 2 threads): the
// density of FluidState::compute_density (seed Eq. (17) with Akinci's wall term),
// PressureTerms::stiffness_denominator over the stored gradients, and the density kernel's
// gradient of every fluid and wall pair. A non-finite position is a blow-up in "density".
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/blowup.h"
#include "core/parallel.h"
#include "sph/fluid/fluid_state.h"
#include "sph/pressure/pressure_terms.h"
#include "tank_scene.h"

namespace lumiflow::sph {
namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

template <int Dim>
bool same_bits(const Vec<Dim>& a, const Vec<Dim>& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// A tank whose fluid is jittered and moved, so that the rows are irregular and some
// particles are near the walls; above the parallel grain size in 3D.
template <int Dim>
FluidState<Dim> moved_tank(double spacing) {
  WcsphParams p = closed_tank<Dim>(0.4, 0.3, spacing, 2.0);
  p.density_kernel = KernelKind::CubicSpline;
  p.pressure_kernel = KernelKind::CubicSpline;
  p.jitter = 0.5;
  FluidState<Dim> s = FluidState<Dim>::from_scene(p, 3);
  for (std::size_t i = 0; i < s.fluid.size(); ++i)
    for (int a = 0; a < Dim; ++a) s.fluid.x[i][a] += 0.2 * spacing * std::sin(17.0 * static_cast<double>(i) + a);
  return s;
}

template <int Dim>
void expect_same_as_the_separate_passes(double spacing, int threads) {
  SCOPED_TRACE(testing::Message() << Dim << "D, " << threads << " threads");
  ThreadScope scope(threads);
  FluidState<Dim> s = moved_tank<Dim>(spacing);
  ASSERT_GT(s.boundary.size(), 0u);
  s.find_neighbours();
  s.compute_density(0);
  const std::vector<double> rho = s.fluid.rho;
  std::fill(s.fluid.rho.begin(), s.fluid.rho.end(), 0.0);
  PairGradients<Dim> g;
  std::vector<double> denominator;
  g.build(s, 0, denominator);
  EXPECT_TRUE(same_bits(s.fluid.rho, rho));
  const PressureTerms<Dim> terms(s, g);
  std::size_t wall_pairs = 0;
  for (std::size_t i = 0; i < s.fluid.size(); ++i) {
    const double d = terms.stiffness_denominator(i);
    ASSERT_EQ(std::memcmp(&denominator[i], &d, sizeof d), 0) << i;
    std::size_t t = g.offset[i];
    for (std::uint32_t j : s.nbr.row(i)) {
      const Vec<Dim> r = s.fluid.x[i] - s.fluid.x[j];
      ASSERT_TRUE(same_bits(g.fluid[t++], s.w_density.gradient(r, length(r)))) << i << " " << j;
    }
    ASSERT_EQ(t, g.offset[i + 1]);
    t = g.wall_offset[i];
    for (std::uint32_t k : s.boundary_nbr.row(i)) {
      const Vec<Dim> r = s.fluid.x[i] - s.boundary.x[k];
      ASSERT_TRUE(same_bits(g.wall[t++], s.w_density.gradient(r, length(r)))) << i << " wall " << k;
    }
    ASSERT_EQ(t, g.wall_offset[i + 1]);
    wall_pairs += s.boundary_nbr.row(i).size();
  }
  EXPECT_GT(wall_pairs, 0u);  // the wall terms are exercised
}

TEST(PairGradients, DensityAndDenominatorsAreTheSeparatePassesBits) {
  for (int threads : {1, 2}) {
    expect_same_as_the_separate_passes<2>(0.01, threads);  // 1,200 particles
    expect_same_as_the_separate_passes<3>(0.02, threads);  // 6,000 particles
  }
}

TEST(PairGradients, NonFiniteDensityIsABlowUpInTheDensityPhase) {
  FluidState<2> s = moved_tank<2>(0.02);
  s.find_neighbours();
  s.fluid.x[7][0] = std::numeric_limits<double>::quiet_NaN();  // after the search: its pairs see it
  PairGradients<2> g;
  std::vector<double> denominator;
  try {
    g.build(s, 12, denominator);
    FAIL() << "no blow-up";
  } catch (const BlowUpError& e) {
    EXPECT_EQ(e.step(), 12);
    EXPECT_EQ(e.phase(), "density");
  }
}

}  // namespace
}  // namespace lumiflow::sph
