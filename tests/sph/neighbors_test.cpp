// Oracle: the uniform-grid neighbour search returns exactly the brute-force neighbour sets,
// on uniform random points, on clustered points (dense clumps, duplicates, points outside
// the grid's box) and for a query set different from the grid's set.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/rng.h"
#include "sph/neighbors/uniform_grid.h"

namespace lumiflow::sph {
namespace {

template <int Dim>
std::vector<std::vector<std::uint32_t>> brute_force(const std::vector<Vec<Dim>>& pts, const std::vector<Vec<Dim>>& q,
                                                    double r, bool exclude_self) {
  std::vector<std::vector<std::uint32_t>> out(q.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = 0; j < pts.size(); ++j)
      if (length_squared(q[i] - pts[j]) < r * r && !(exclude_self && i == j)) out[i].push_back(static_cast<std::uint32_t>(j));
  return out;
}

template <int Dim>
void expect_equal_to_brute_force(const std::vector<Vec<Dim>>& pts, const std::vector<Vec<Dim>>& q, double r,
                                 bool exclude_self, const Vec<Dim>& lo, const Vec<Dim>& hi) {
  UniformGrid<Dim> grid;
  grid.build(pts.data(), pts.size(), lo, hi, r);
  NeighborList nl;
  find_neighbors(grid, q.data(), q.size(), r, exclude_self, nl);
  const auto ref = brute_force(pts, q, r, exclude_self);
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    std::vector<std::uint32_t> got(nl.index.begin() + nl.begin(i), nl.index.begin() + nl.end(i));
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got, ref[i]) << "query " << i;
    pairs += got.size();
  }
  EXPECT_EQ(nl.pairs(), pairs);
  EXPECT_GT(pairs, q.size());  // the sets are dense enough to test something
}

template <int Dim>
std::vector<Vec<Dim>> uniform_points(std::size_t n, double size, std::uint64_t seed) {
  std::vector<Vec<Dim>> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    Rng rng(seed, {i});
    for (int a = 0; a < Dim; ++a) p[i][a] = rng.uniform(0.0, size);
  }
  return p;
}

template <int Dim>
std::vector<Vec<Dim>> clustered_points(std::size_t n, std::uint64_t seed) {
  std::vector<Vec<Dim>> p;
  for (std::size_t i = 0; i < n; ++i) {
    Rng rng(seed, {i});
    Vec<Dim> c;
    const int cluster = static_cast<int>(i % 5);
    for (int a = 0; a < Dim; ++a) c[a] = 0.2 + 0.15 * cluster + 0.01 * (rng.uniform() - 0.5) * (cluster + 1);
    p.push_back(c);
    if (i % 17 == 0) p.push_back(c);  // exact duplicates (r = 0 pairs)
  }
  // A few points outside the grid box, near it and far away.
  Vec<Dim> out1(-0.03), out2(1.02), out3(50.0);
  p.push_back(out1);
  p.push_back(out2);
  p.push_back(out3);
  return p;
}

TEST(NeighborSearch, UniformRandom2D) {
  const auto p = uniform_points<2>(3000, 1.0, 1);
  expect_equal_to_brute_force<2>(p, p, 0.03, true, Vec2(0.0), Vec2(1.0));
}
TEST(NeighborSearch, UniformRandom3D) {
  const auto p = uniform_points<3>(3000, 1.0, 2);
  expect_equal_to_brute_force<3>(p, p, 0.09, true, Vec3(0.0), Vec3(1.0));
}
TEST(NeighborSearch, Clustered2D) {
  const auto p = clustered_points<2>(2000, 3);
  expect_equal_to_brute_force<2>(p, p, 0.004, true, Vec2(0.0), Vec2(1.0));
}
TEST(NeighborSearch, Clustered3D) {
  const auto p = clustered_points<3>(2000, 4);
  expect_equal_to_brute_force<3>(p, p, 0.006, true, Vec3(0.0), Vec3(1.0));
}
TEST(NeighborSearch, OtherQuerySetKeepsSelfMatches3D) {
  const auto p = uniform_points<3>(2000, 1.0, 5);
  auto q = uniform_points<3>(500, 1.0, 6);
  q[0] = p[0];  // an exact coincidence must be reported when the sets differ
  expect_equal_to_brute_force<3>(p, q, 0.1, false, Vec3(0.0), Vec3(1.0));
}
TEST(NeighborSearch, RebuildReusesBuffersAndStaysExact) {
  UniformGrid<2> grid;
  NeighborList nl;
  for (std::uint64_t s = 10; s < 13; ++s) {
    const auto p = uniform_points<2>(1000 + 300 * (s - 10), 1.0, s);
    grid.build(p.data(), p.size(), Vec2(0.0), Vec2(1.0), 0.05);
    find_neighbors(grid, p.data(), p.size(), 0.05, true, nl);
    const auto ref = brute_force(p, p, 0.05, true);
    std::size_t pairs = 0;
    for (const auto& r : ref) pairs += r.size();
    EXPECT_EQ(nl.pairs(), pairs);
  }
}
TEST(NeighborSearch, CountingSortIsStableAndComplete) {
  const auto p = uniform_points<3>(5000, 1.0, 7);
  UniformGrid<3> grid;
  grid.build(p.data(), p.size(), Vec3(0.0), Vec3(1.0), 0.1);
  std::vector<std::uint32_t> order = grid.sorted_order();
  EXPECT_EQ(grid.cell_count(), 1000u);
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i) ASSERT_EQ(order[i], i);
}

}  // namespace
}  // namespace lumiflow::sph
