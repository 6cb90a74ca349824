// Oracle: the uniform-grid neighbour search returns exactly the brute-force neighbour sets,
// on uniform random points, on clustered points (dense clumps, duplicates, points outside
// the grid's box) and for a query set different from the grid's set; each row is in the
// order (cell of j, j) that fixes the summation order of the SPH passes, also where the query
// skips cells; the Z-order is a permutation in Morton order of the cells; the owner-first
// chunk loop visits every chunk exactly once.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "core/parallel.h"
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
  // The row order: ascending (cell of j, j), cells numbered x-fastest.
  auto cell_of = [&](std::uint32_t j) {
    const auto c = grid.coordinates_of(pts[j]);
    std::size_t id = static_cast<std::size_t>(c[Dim - 1]);
    for (int a = Dim - 2; a >= 0; --a) id = id * static_cast<std::size_t>(grid.dims()[static_cast<std::size_t>(a)]) + static_cast<std::size_t>(c[a]);
    return id;
  };
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    std::vector<std::uint32_t> got(nl.row(i).begin(), nl.row(i).end());
    for (std::size_t k = 1; k < got.size(); ++k)
      ASSERT_LT(std::make_pair(cell_of(got[k - 1]), got[k - 1]), std::make_pair(cell_of(got[k]), got[k])) << "query " << i;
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

TEST(NeighborSearch, SameRowsForOneAndTwoThreads) {
  const auto p = uniform_points<3>(20000, 1.0, 8);  // above the grain size: parallel build and fill
  auto rows = [&](int threads) {
    ThreadScope scope(threads);
    UniformGrid<3> grid;
    grid.build_fitted(p.data(), p.size(), Vec3(-1.0), Vec3(2.0), 0.05);
    NeighborList nl;
    find_neighbors(grid, p.data(), p.size(), 0.05, true, nl);
    std::vector<std::vector<std::uint32_t>> out;
    for (std::size_t i = 0; i < p.size(); ++i) out.emplace_back(nl.row(i).begin(), nl.row(i).end());
    return std::make_pair(grid.sorted_order(), out);
  };
  EXPECT_EQ(rows(1), rows(2));
}

TEST(NeighborSearch, ZOrderIsAPermutationInMortonOrderOfTheCells) {
  const auto p = uniform_points<3>(3000, 1.0, 9);
  UniformGrid<3> grid;
  grid.build(p.data(), p.size(), Vec3(0.0), Vec3(1.0), 0.1);
  const std::vector<std::uint32_t> order = grid.z_order();
  auto key = [&](std::uint32_t j) {
    const auto c = grid.coordinates_of(p[j]);
    std::uint64_t k = 0;
    for (int bit = 0; bit < 21; ++bit)
      for (int a = 0; a < 3; ++a) k |= ((static_cast<std::uint64_t>(c[static_cast<std::size_t>(a)]) >> bit) & 1u) << (3 * bit + a);
    return k;
  };
  for (std::size_t k = 1; k < order.size(); ++k)
    ASSERT_LT(std::make_pair(key(order[k - 1]), order[k - 1]), std::make_pair(key(order[k]), order[k])) << k;
  std::vector<std::uint32_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(sorted.size(), p.size());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
}

// Every chunk exactly once with 2 threads, also when one thread is slow (it sleeps 10× longer
// in each chunk, so the other takes chunks from the end of its share; how many is printed
// only, it depends on the machine's load).
TEST(ParticleLoops, OwnerFirstChunksCoverEveryChunkOnce) {
  ThreadScope scope(2);
  const std::ptrdiff_t n = 20000, chunk = particle_chunk(n);
  const std::ptrdiff_t chunks = (n + chunk - 1) / chunk;
  for (bool slow : {false, true}) {
    std::vector<std::atomic<int>> seen(static_cast<std::size_t>(chunks));
    std::vector<int> by(static_cast<std::size_t>(chunks), -1);
    for_each_particle_chunk(n, chunk, [&](std::ptrdiff_t c, std::ptrdiff_t b, std::ptrdiff_t e) {
      EXPECT_EQ(b, c * chunk);
      EXPECT_EQ(e, std::min(n, (c + 1) * chunk));
      seen[static_cast<std::size_t>(c)]++;
      by[static_cast<std::size_t>(c)] = thread_index();
      std::this_thread::sleep_for(std::chrono::microseconds(slow && thread_index() == 0 ? 1000 : 100));
    });
    for (std::ptrdiff_t c = 0; c < chunks; ++c) ASSERT_EQ(seen[static_cast<std::size_t>(c)].load(), 1) << c;
    std::printf("%s: thread 0 ran %td of %td chunks\n", slow ? "slow thread 0" : "equal threads",
                std::count(by.begin(), by.end(), 0), chunks);
  }
}

}  // namespace
}  // namespace lumiflow::sph
