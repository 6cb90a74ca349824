// The fast multigrid transfers (multigrid_fast_transfer.h) against their reference definition
// (multigrid_transfer.h), bit for bit, on every level of hierarchies over 2D and 3D grids of
// odd and even sizes, with and without solids, on one and two threads.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "core/parallel.h"
#include "core/rng.h"
#include "euler/projection/multigrid.h"
#include "euler/projection/multigrid_fast_transfer.h"

namespace lumiflow::euler {
namespace {

// A solid mask with about `fraction` of the cells solid (0: none).
template <int Dim>
std::vector<std::uint8_t> random_solids(const IVec<Dim>& n, double fraction, std::uint64_t seed) {
  std::vector<std::uint8_t> solid(static_cast<std::size_t>(volume<Dim>(n)), 0);
  for (std::size_t id = 0; id < solid.size(); ++id) solid[id] = Rng(seed, {id}).uniform(0.0, 1.0) < fraction;
  return solid;
}

// Values in [-1, 1] on the cells with an equation, 0 elsewhere (the padding included).
template <int Dim>
std::vector<double> random_vector(const PoissonLevel<Dim>& A, std::uint64_t seed) {
  std::vector<double> v = A.vector();
  for (std::ptrdiff_t c = 0; c < A.size; ++c)
    if (A.active[static_cast<std::size_t>(c)]) v[static_cast<std::size_t>(c)] = Rng(seed, {std::uint64_t(c)}).uniform(-1.0, 1.0);
  return v;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

template <int Dim>
void expect_fast_equals_reference(const IVec<Dim>& n, double solid_fraction) {
  const PoissonLevel<Dim> fine = build_fine_level<Dim>(n, random_solids<Dim>(n, solid_fraction, 7));
  Multigrid<Dim> mg;
  mg.build(fine, 2);
  ASSERT_GT(mg.levels(), 1);
  for (int threads : {1, 2}) {
    ThreadScope scope(threads);
    for (int l = 0; l + 1 < mg.levels(); ++l) {
      SCOPED_TRACE(testing::Message() << "level " << l << ", " << threads << " thread(s)");
      const PoissonLevel<Dim>& F = mg.level(l);
      const PoissonLevel<Dim>& C = mg.level(l + 1);
      const TransferLevels<Dim> levels{F, C, mg.transfer(l)};
      const std::vector<double> b = random_vector(F, 11 + l), x = random_vector(F, 13 + l);
      std::vector<double> fast_b = C.vector(), reference_b = C.vector();
      fast::restrict_residual(levels, b, x, fast_b);
      reference::restrict_residual(levels, b, x, reference_b);
      EXPECT_TRUE(same_bits(fast_b, reference_b)) << "restriction";
      const std::vector<double> coarse_x = random_vector(C, 17 + l);
      std::vector<double> fast_x = x, reference_x = x;
      fast::prolong_add(levels, coarse_x, fast_x);
      reference::prolong_add(levels, coarse_x, reference_x);
      EXPECT_TRUE(same_bits(fast_x, reference_x)) << "prolongation";
    }
  }
}

TEST(MultigridTransfer, FastEqualsReference2D) {
  for (const IVec<2>& n : {IVec<2>{16, 16}, IVec<2>{17, 9}, IVec<2>{33, 20}, IVec<2>{3, 18}, IVec<2>{96, 97}})
    for (double solids : {0.0, 0.15}) {
      SCOPED_TRACE(testing::Message() << n[0] << "x" << n[1] << ", solids " << solids);
      expect_fast_equals_reference<2>(n, solids);
    }
}

TEST(MultigridTransfer, FastEqualsReference3D) {
  for (const IVec<3>& n : {IVec<3>{8, 8, 8}, IVec<3>{9, 7, 12}, IVec<3>{3, 10, 5}, IVec<3>{24, 25, 23}})
    for (double solids : {0.0, 0.15}) {
      SCOPED_TRACE(testing::Message() << n[0] << "x" << n[1] << "x" << n[2] << ", solids " << solids);
      expect_fast_equals_reference<3>(n, solids);
    }
}

}  // namespace
}  // namespace lumiflow::euler
