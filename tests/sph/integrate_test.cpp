// The fused end-of-step loop of Wcsph::integrate against its plain version (the same rules,
// one pass each): the same bits of every position and velocity, the same wall-clamp count and
// the same blow-up, for each wall model, with and without the velocity clamp, in 2D and 3D.
#include <gtest/gtest.h>

#include <cstring>
#include <optional>
#include <string>

#include "core/blowup.h"
#include "sph/wcsph/wcsph.h"

namespace lumiflow::sph {
namespace {

template <int Dim>
bool same_bits(const std::vector<Vec<Dim>>& a, const std::vector<Vec<Dim>>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec<Dim>)) == 0;
}

// A block thrown at the walls of a small box, so that every wall rule acts.
WcsphParams thrown_block(int dim, WallModel walls) {
  WcsphParams p;
  p.dim = dim;
  p.walls = walls;
  p.restitution = 0.7;
  p.box_lo.assign(static_cast<std::size_t>(dim), -0.3);
  p.box_hi.assign(static_cast<std::size_t>(dim), 0.3);
  const double half = dim == 2 ? 0.2 : 0.1;
  FluidBlock b{std::vector<double>(static_cast<std::size_t>(dim), -half), std::vector<double>(static_cast<std::size_t>(dim), half),
               std::vector<double>(static_cast<std::size_t>(dim), 0.0)};
  b.velocity[0] = 3.0;
  b.velocity[1] = -2.0;
  p.blocks = {b};
  p.gravity.assign(static_cast<std::size_t>(dim), 0.0);
  p.gravity[1] = -9.8;
  return p;
}

template <int Dim>
struct Outcome {
  std::vector<Vec<Dim>> x, v;
  std::int64_t clamps = 0;
  std::optional<std::string> blowup;
};

template <int Dim>
Outcome<Dim> run(const WcsphParams& p, typename Wcsph<Dim>::IntegrateLoop loop, int steps) {
  Wcsph<Dim> s(p, 7);
  s.set_integrate_loop(loop);
  Outcome<Dim> o;
  try {
    for (int k = 0; k < steps; ++k) s.step();
  } catch (const BlowUpError& e) {
    o.blowup = e.what();
  }
  o.x = s.fluid().x;
  o.v = s.fluid().v;
  o.clamps = s.wall_clamps();
  return o;
}

template <int Dim>
void expect_same(const WcsphParams& p, int steps, const std::string& what) {
  using Loop = typename Wcsph<Dim>::IntegrateLoop;
  const Outcome<Dim> fused = run<Dim>(p, Loop::Fused, steps), passes = run<Dim>(p, Loop::Passes, steps);
  EXPECT_TRUE(same_bits(fused.x, passes.x)) << what;
  EXPECT_TRUE(same_bits(fused.v, passes.v)) << what;
  EXPECT_EQ(fused.clamps, passes.clamps) << what;
  EXPECT_EQ(fused.blowup, passes.blowup) << what;
}

TEST(WcsphIntegrate, FusedLoopGivesTheBitsOfThePlainPasses) {
  for (const auto& [name, walls] : kWallModels)
    for (double vmax : {0.0, 2.5}) {
      WcsphParams p2 = thrown_block(2, walls), p3 = thrown_block(3, walls);
      p2.max_velocity = p3.max_velocity = vmax;
      p2.jitter = p3.jitter = 0.3;
      expect_same<2>(p2, 80, "2D " + name + " vmax " + std::to_string(vmax));
      expect_same<3>(p3, 20, "3D " + name + " vmax " + std::to_string(vmax));
    }
}

// The wall rules act in these runs (else the comparison would not test them).
TEST(WcsphIntegrate, TheThrownBlockHitsTheWalls) {
  const Outcome<2> o = run<2>(thrown_block(2, WallModel::Clamp), Wcsph<2>::IntegrateLoop::Fused, 80);
  EXPECT_GT(o.clamps, 0);
  EXPECT_FALSE(o.blowup.has_value());
}

// A blow-up (the seed's 3D constants in 2D) is the same error in both loops.
TEST(WcsphIntegrate, SameBlowUpInBothLoops) {
  WcsphParams p;
  p.kernel_constants = KernelConstants::ThreeDInTwoD;
  p.jitter = 1.0;
  p.blocks = {{{-0.2, -0.2}, {0.2, 0.2}, {0.0, 0.0}}};
  expect_same<2>(p, 400, "3d_in_2d");
  EXPECT_TRUE(run<2>(p, Wcsph<2>::IntegrateLoop::Passes, 400).blowup.has_value());
}

}  // namespace
}  // namespace lumiflow::sph
