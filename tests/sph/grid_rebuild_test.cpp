// Oracle for the neighbour grid's rebuild (its bounding box and its parallel counting sort):
// for many particle counts (empty, one, around the parallel grain size, odd counts that the
// threads' slices do not divide), dense and sparse sets (more cells than particles), points
// outside the box and a NaN, and 1, 2, 3, 4 and 8 threads, the grid equals a serial stable
// sort by cell written here (the grid's sorted order, slots, sorted coordinates, size in
// cells), its cells are those of the independently computed bounding box, and its neighbour
// rows equal brute force in (cell of j, j) order; with a periodic axis and with workers that
// never join (a core taken by another process), the rebuild gives the same grid and rows as
// one thread.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <vector>

#include "core/parallel.h"
#include "core/rng.h"
#include "core/thread_pool.h"
#include "sph/neighbors/uniform_grid.h"

namespace lumiflow::sph {
namespace {

constexpr int kThreadCounts[] = {1, 2, 3, 4, 8};

template <int Dim>
bool same_bits(const Vec<Dim>& a, const Vec<Dim>& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// n points in [0, size)^Dim; every 97th just outside [0, 1]^Dim or far away, one NaN with `nan`.
template <int Dim>
std::vector<Vec<Dim>> points(std::size_t n, double size, std::uint64_t seed, bool nan = false) {
  std::vector<Vec<Dim>> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    Rng rng(seed, {i});
    for (int a = 0; a < Dim; ++a) p[i][a] = rng.uniform(0.0, size);
    if (i % 97 == 50) p[i][0] = i % 2 == 0 ? -0.01 : 40.0;
  }
  if (nan && n > 3) p[n / 3][Dim - 1] = std::numeric_limits<double>::quiet_NaN();
  return p;
}

// What the grid must be: the box (fit: the points' bounding box clipped to [lo, hi]), its
// cells of size h, and the points in ascending (cell, index) order.
template <int Dim>
struct Expected {
  std::array<int, Dim> dims{};
  std::size_t cells = 1;
  std::vector<std::uint32_t> order;
  std::vector<std::size_t> cell;  // cell of each point
};

template <int Dim>
Expected<Dim> expected_grid(const std::vector<Vec<Dim>>& p, Vec<Dim> lo, Vec<Dim> hi, double h, bool fit) {
  Expected<Dim> g;
  Vec<Dim> l = lo, u = hi;
  if (fit) {
    l = hi;
    u = lo;
    for (const Vec<Dim>& x : p)
      for (int a = 0; a < Dim; ++a)
        if (!std::isnan(x[a])) {
          l[a] = std::min(l[a], x[a]);
          u[a] = std::max(u[a], x[a]);
        }
    l = max(l, lo);
    u = min(u, hi);
  }
  const double inv = 1.0 / h;
  for (int a = 0; a < Dim; ++a) {
    g.dims[static_cast<std::size_t>(a)] = std::max(1, static_cast<int>(std::ceil((u[a] - l[a]) * inv)));
    g.cells *= static_cast<std::size_t>(g.dims[static_cast<std::size_t>(a)]);
  }
  for (const Vec<Dim>& x : p) {
    std::size_t id = 0;
    for (int a = Dim - 1; a >= 0; --a) {
      const int d = g.dims[static_cast<std::size_t>(a)];
      const double t = (x[a] - l[a]) * inv;
      const int c = t >= 0.0 ? (t < d - 1 ? static_cast<int>(t) : d - 1) : 0;  // NaN: cell 0
      id = id * static_cast<std::size_t>(d) + static_cast<std::size_t>(c);
    }
    g.cell.push_back(id);
  }
  g.order.resize(p.size());
  std::iota(g.order.begin(), g.order.end(), 0u);
  std::stable_sort(g.order.begin(), g.order.end(), [&](std::uint32_t a, std::uint32_t b) { return g.cell[a] < g.cell[b]; });
  return g;
}

template <int Dim>
void expect_grid(const UniformGrid<Dim>& grid, const std::vector<Vec<Dim>>& p, const Expected<Dim>& want) {
  ASSERT_EQ(grid.dims(), want.dims);
  ASSERT_EQ(grid.cell_count(), want.cells);
  ASSERT_EQ(grid.sorted_order(), want.order);
  for (std::size_t s = 0; s < p.size(); ++s) {
    const std::uint32_t i = grid.sorted_index()[s];
    ASSERT_EQ(grid.slot_of(i), s);
    Vec<Dim> xs;
    for (int a = 0; a < Dim; ++a) xs[a] = grid.sorted_coordinate(a)[s];
    ASSERT_TRUE(same_bits(xs, p[i])) << "slot " << s;
  }
}

template <int Dim>
std::vector<std::vector<std::uint32_t>> rows_of(const UniformGrid<Dim>& grid, const std::vector<Vec<Dim>>& p, double r) {
  NeighborList nl;
  find_neighbors(grid, p.data(), p.size(), r, true, nl);
  std::vector<std::vector<std::uint32_t>> rows;
  for (std::size_t i = 0; i < p.size(); ++i) rows.emplace_back(nl.row(i).begin(), nl.row(i).end());
  return rows;
}

// Brute force in the rows' order: ascending (cell of j, j).
template <int Dim>
std::vector<std::vector<std::uint32_t>> brute_force_rows(const std::vector<Vec<Dim>>& p, double r, const Expected<Dim>& g) {
  std::vector<std::vector<std::uint32_t>> rows(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t j : g.order)
      if (j != i && length_squared(p[i] - p[j]) < r * r) rows[i].push_back(j);
  }
  return rows;
}

template <int Dim>
void check_rebuilds(const std::vector<Vec<Dim>>& p, double h, bool brute_force) {
  const Vec<Dim> lo(0.0), hi(1.0);
  for (bool fit : {false, true}) {
    const Expected<Dim> want = expected_grid<Dim>(p, fit ? Vec<Dim>(-1.0) : lo, fit ? Vec<Dim>(2.0) : hi, h, fit);
    std::vector<std::vector<std::uint32_t>> reference;
    if (brute_force) reference = brute_force_rows<Dim>(p, h, want);
    UniformGrid<Dim> reused;  // one grid rebuilt for every thread count: its buffers are reused
    for (int threads : kThreadCounts) {
      SCOPED_TRACE(testing::Message() << p.size() << " points, fit " << fit << ", " << threads << " threads");
      ThreadScope scope(threads);
      if (fit) reused.build_fitted(p.data(), p.size(), Vec<Dim>(-1.0), Vec<Dim>(2.0), h);
      else reused.build(p.data(), p.size(), lo, hi, h);
      expect_grid(reused, p, want);
      const auto rows = rows_of(reused, p, h);
      if (brute_force) ASSERT_EQ(rows, reference);
      else if (threads == 1) reference = rows;
      else ASSERT_EQ(rows, reference);
    }
  }
}

TEST(GridRebuild, EqualsTheSerialStableSortAndBruteForce2D) {
  // Sizes around the grain size (4,096), and odd sizes.
  for (std::size_t n : {0, 1, 2, 100, 4095, 4096, 4097, 6400, 8191, 8192, 8193, 10001}) {
    const auto p = points<2>(n, 1.0, 100 + n, n == 6400);
    check_rebuilds<2>(p, 0.02, true);
  }
}

TEST(GridRebuild, EqualsTheSerialStableSortAndBruteForce3D) {
  for (std::size_t n : {0, 1, 5, 3000, 5000, 8192, 9001}) {
    const auto p = points<3>(n, 1.0, 200 + n, n == 5000);
    check_rebuilds<3>(p, 0.08, true);
  }
}

TEST(GridRebuild, EqualsTheSerialStableSortForLargeAndSparseSets) {
  // Large sets, odd counts, and sparse sets (more cells than points); rows against one
  // thread's.
  for (std::size_t n : {32768, 40001, 70001}) check_rebuilds<3>(points<3>(n, 1.0, 300 + n), 0.04, false);
  for (std::size_t n : {5000, 20001}) check_rebuilds<2>(points<2>(n, 1.0, 400 + n), 0.002, false);
  check_rebuilds<3>(points<3>(12000, 1.0, 500), 0.01, false);
}

TEST(GridRebuild, PeriodicAxisGivesTheSameGridForEveryThreadCount) {
  const auto p = points<3>(30000, 1.0, 600);
  PeriodicBox<3> box;
  box.periodic = {true, false, true};
  box.lo = Vec3(0.0);
  box.length = Vec3(1.0);
  std::vector<std::uint32_t> order, z;
  std::vector<std::vector<std::uint32_t>> rows;
  for (int threads : kThreadCounts) {
    SCOPED_TRACE(testing::Message() << threads << " threads");
    ThreadScope scope(threads);
    UniformGrid<3> grid;
    grid.set_periodic(box);
    grid.build_fitted(p.data(), p.size(), Vec3(-0.1), Vec3(1.1), 0.05);
    if (threads == 1) {
      order = grid.sorted_order();
      z = grid.z_order();
      rows = rows_of(grid, p, 0.05);
      continue;
    }
    ASSERT_EQ(grid.sorted_order(), order);
    ASSERT_EQ(grid.z_order(), z);  // the cell starts too
    ASSERT_EQ(rows_of(grid, p, 0.05), rows);
  }
}

TEST(GridRebuild, WorkersThatNeverJoinLeaveTheSameGrid) {
  const auto p = points<3>(40000, 1.0, 700);
  const Expected<3> want = expected_grid<3>(p, Vec3(-1.0), Vec3(2.0), 0.05, true);
  ThreadScope scope(2);
  UniformGrid<3> grid;
  grid.build_fitted(p.data(), p.size(), Vec3(-1.0), Vec3(2.0), 0.05);  // the workers start
  const auto rows = rows_of(grid, p, 0.05);
  const bool previous = ThreadPool::stall_workers_for_testing(true);
  UniformGrid<3> alone;
  alone.build_fitted(p.data(), p.size(), Vec3(-1.0), Vec3(2.0), 0.05);
  const auto alone_rows = rows_of(alone, p, 0.05);
  ThreadPool::stall_workers_for_testing(previous);
  expect_grid(alone, p, want);
  EXPECT_EQ(alone_rows, rows);
}

}  // namespace
}  // namespace lumiflow::sph
