// Poisson solver oracles: a manufactured (non-eigenvector) solution converges at second
// order; every solver agrees with Eigen's sparse CG; the reported residual is honest;
// multigrid-preconditioned CG needs a flat number of iterations; the seed Jacobi matches a
// literal transcription of the report's loop.
#include <gtest/gtest.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <cmath>
#include <cstdio>

#include "core/parallel.h"
#include "euler/projection/multigrid.h"
#include "euler/projection/poisson_solver.h"
#include "test_util.h"

namespace lumiflow::euler {
namespace {

using test::random_rhs;

template <int Dim>
std::vector<double> solve_with(const std::string& name, const PoissonLevel<Dim>& A, const std::vector<double>& b,
                               double tol, PoissonStats* stats = nullptr) {
  PoissonParams p;
  p.solver = name;
  p.tolerance = tol;
  auto s = make_poisson_solver<Dim>(p);
  s->setup(A);
  std::vector<double> x = A.vector();
  const PoissonStats st = s->solve(A, b, x);
  if (stats) *stats = st;
  return x;
}

template <int Dim>
std::vector<double> eigen_solve(const PoissonLevel<Dim>& A, const std::vector<double>& b) {
  std::vector<Eigen::Triplet<double>> t;
  for (std::ptrdiff_t c = 0; c < A.size; ++c) {
    if (A.diag[c] <= 0) continue;
    t.emplace_back(c, c, A.diag[c]);
    for (int a = 0; a < Dim; ++a) {
      const std::ptrdiff_t up = c + A.stride[a];
      if (A.cp[a][c] > 0) {
        t.emplace_back(c, up, -A.cp[a][c]);
        t.emplace_back(up, c, -A.cp[a][c]);
      }
    }
  }
  // Rows of ghost and solid cells are the identity (their b is 0).
  for (std::ptrdiff_t c = 0; c < A.size; ++c)
    if (A.diag[c] <= 0) t.emplace_back(c, c, 1.0);
  Eigen::SparseMatrix<double> M(A.size, A.size);
  M.setFromTriplets(t.begin(), t.end());
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(1e-13);
  cg.setMaxIterations(100000);
  cg.compute(M);
  Eigen::VectorXd rhs = Eigen::Map<const Eigen::VectorXd>(b.data(), A.size);
  Eigen::VectorXd x = cg.solve(rhs);
  return std::vector<double>(x.data(), x.data() + x.size());
}

// Pressure is defined up to a constant per region: compare after removing the mean.
template <int Dim>
double max_difference_mod_constant(const PoissonLevel<Dim>& A, std::vector<double> x, std::vector<double> y) {
  A.remove_null_space(x);
  A.remove_null_space(y);
  double m = 0;
  for (std::ptrdiff_t c = 0; c < A.size; ++c) m = std::max(m, std::abs(x[c] - y[c]));
  return m;
}

PoissonLevel<2> plate_system(int nx, int ny) {
  MacGrid<2> g({nx, ny}, 1.0);
  test::add_plate(g);
  return build_fine_level<2>(g.n, g.solid);
}

// The fine level's unit-link stencil (no weight arrays read; its plain Gauss–Seidel half
// sweeps four cells at a time, unit_gauss_seidel_row.h, with a scalar tail on these 13-cell
// rows) gives the same bits as the weighted stencil for vectors that are 0 where there is no
// equation (solids, ghosts).
TEST(Poisson, UnitLinkStencilEqualsTheWeightedOne) {
  MacGrid<3> g({13, 11, 9}, 1.0);
  for (std::ptrdiff_t id = 0; id < g.cell_count(); ++id) {
    const IVec<3> c = g.density.coord(id);
    if ((c[0] >= 4 && c[0] <= 7 && c[1] >= 3 && c[1] <= 6 && c[2] >= 2 && c[2] <= 5) || (c[0] == 10 && c[2] == 3))
      g.solid[static_cast<std::size_t>(id)] = 1;
  }
  const PoissonLevel<3> unit = build_fine_level<3>(g.n, g.solid);
  ASSERT_TRUE(unit.unit_links);
  PoissonLevel<3> weighted = unit;
  weighted.unit_links = false;
  std::vector<double> x = random_rhs(unit, 3), b = random_rhs(unit, 4);
  for (std::ptrdiff_t c = 0; c < unit.size; ++c)
    if (unit.diag[c] <= 0) {
      ASSERT_EQ(x[c], 0.0);  // the invariant the shortcut relies on
    }
  std::vector<double> y1 = unit.vector(), y2 = unit.vector();
  unit.apply(x, y1);
  weighted.apply(x, y2);
  EXPECT_EQ(y1, y2);
  unit.residual(b, x, y1);
  weighted.residual(b, x, y2);
  EXPECT_EQ(y1, y2);
  std::vector<double> x1 = x, x2 = x;
  for (int colour : {0, 1, 0}) {
    unit.gauss_seidel_colour(b, x1, colour, 1.0);
    weighted.gauss_seidel_colour(b, x2, colour, 1.0);
    unit.gauss_seidel_colour(b, x1, colour, 1.7);
    weighted.gauss_seidel_colour(b, x2, colour, 1.7);
  }
  EXPECT_EQ(x1, x2);
  double moved = 0.0;
  for (std::ptrdiff_t c = 0; c < unit.size; ++c) moved = std::max(moved, std::abs(x1[c] - x[c]));
  EXPECT_GT(moved, 1e-3);  // the sweeps did something
}

// The one-pass sweeps (layer_wavefront) are the two half sweeps bit for bit, on the unit and
// the weighted stencil, plain and over-relaxed, from zero, in both colour orders, on 1, 2, 3
// and 5 threads (chunks of one or two layers, and empty ones on the 3-layer level). The levels
// have more than kParallelCells cells, so several threads take the barrier path, and solids at
// the ends of the threads' chunks of layers.
constexpr int kThreadCounts[] = {1, 2, 3, 5};

template <int Dim>
void expect_one_pass_sweeps_equal_half_sweeps(const PoissonLevel<Dim>& unit) {
  ASSERT_TRUE(unit.unit_links);
  ASSERT_GE(unit.size, kParallelCells);
  PoissonLevel<Dim> weighted = unit;
  weighted.unit_links = false;
  const std::vector<double> b = random_rhs(unit, 7), x0 = random_rhs(unit, 8);
  for (const PoissonLevel<Dim>* A : {&unit, static_cast<const PoissonLevel<Dim>*>(&weighted)}) {
    for (double omega : {1.0, 1.7})
      for (int first : {0, 1}) {
        std::vector<double> two = x0;
        for (int k = 0; k < 2; ++k) {
          A->gauss_seidel_colour(b, two, first, omega);
          A->gauss_seidel_colour(b, two, 1 - first, omega);
        }
        for (int threads : kThreadCounts) {
          ThreadScope scope(threads);
          std::vector<double> one = x0;
          for (int k = 0; k < 2; ++k) A->gauss_seidel_sweep(b, one, first, omega);
          EXPECT_EQ(one, two) << "unit " << A->unit_links << " omega " << omega << " first " << first << " threads "
                              << threads;
        }
      }
    std::vector<double> two(static_cast<std::size_t>(A->size), 123.0);  // stale values: never read
    for (std::ptrdiff_t c = 0; c < A->size; ++c)
      if (A->diag[c] <= 0) two[c] = 0.0;
    const std::vector<double> stale = two;
    A->gauss_seidel_red_from_zero(b, two);
    A->gauss_seidel_colour(b, two, 1, 1.0);
    for (int threads : kThreadCounts) {
      ThreadScope scope(threads);
      std::vector<double> one = stale;
      A->gauss_seidel_sweep_from_zero(b, one);
      EXPECT_EQ(one, two) << "from zero, unit " << A->unit_links << " threads " << threads;
    }
  }
}

TEST(Poisson, OnePassSweepsEqualTwoHalfSweeps3D) {
  MacGrid<3> g({40, 30, 20}, 1.0);  // two chunks of 10 planes
  test::add_cube(g);
  for (std::ptrdiff_t id = 0; id < g.cell_count(); ++id) {
    const IVec<3> c = g.density.coord(id);
    if (c[2] == 9 && c[0] >= 5 && c[0] < 30) g.solid[static_cast<std::size_t>(id)] = 1;  // a plate at a chunk end
  }
  expect_one_pass_sweeps_equal_half_sweeps<3>(build_fine_level<3>(g.n, g.solid));
}

TEST(Poisson, OnePassSweepsEqualTwoHalfSweepsOnThreeLayers) {
  MacGrid<3> g({64, 64, 3}, 1.0);
  test::add_cube(g);
  expect_one_pass_sweeps_equal_half_sweeps<3>(build_fine_level<3>(g.n, g.solid));
}

TEST(Poisson, OnePassSweepsEqualTwoHalfSweeps2D) {
  MacGrid<2> g({150, 100}, 1.0);  // two chunks of 50 rows; the plate at row 50
  test::add_plate(g);
  expect_one_pass_sweeps_equal_half_sweeps<2>(build_fine_level<2>(g.n, g.solid));
}

TEST(Poisson, AllSolversAgreeWithEigen2D) {
  const PoissonLevel<2> A = plate_system(24, 20);
  const std::vector<double> b = random_rhs(A, 11);
  const std::vector<double> ref = eigen_solve(A, b);
  double scale = 0;
  for (double v : ref) scale = std::max(scale, std::abs(v));
  for (const std::string name : {"jacobi", "rbgs", "sor", "cg", "mic_pcg", "mgpcg"}) {
    PoissonStats st;
    const std::vector<double> x = solve_with<2>(name, A, b, 1e-11, &st);
    EXPECT_TRUE(st.converged) << name;
    EXPECT_LE(st.relative_residual, 1e-11) << name;
    EXPECT_LT(max_difference_mod_constant(A, x, ref), 1e-7 * scale) << name;
  }
}

TEST(Poisson, AllSolversAgreeWithEigen3D) {
  MacGrid<3> g({10, 12, 12}, 1.0);
  test::add_cube(g);
  const PoissonLevel<3> A = build_fine_level<3>(g.n, g.solid);
  const std::vector<double> b = random_rhs(A, 5);
  const std::vector<double> ref = eigen_solve(A, b);
  double scale = 0;
  for (double v : ref) scale = std::max(scale, std::abs(v));
  for (const std::string name : {"rbgs", "sor", "cg", "mic_pcg", "mgpcg"}) {
    const std::vector<double> x = solve_with<3>(name, A, b, 1e-11);
    EXPECT_LT(max_difference_mod_constant(A, x, ref), 1e-7 * scale) << name;
  }
}

TEST(Poisson, ReportedResidualIsTheTrueResidual) {
  const PoissonLevel<2> A = plate_system(32, 32);
  const std::vector<double> b = random_rhs(A, 3);
  for (const std::string& name : poisson_solver_names()) {
    PoissonStats st;
    const std::vector<double> x = solve_with<2>(name, A, b, 1e-6, &st);
    EXPECT_DOUBLE_EQ(st.relative_residual, relative_residual(A, b, x)) << name;
    if (name != "jacobi_undamped") {
      EXPECT_LE(st.relative_residual, 1e-6) << name;
    }
    EXPECT_GT(st.iterations, 0) << name;
  }
}

// Neumann problem on [0,1]² with p = f(x) f(y), f = x³/3 − x²/2 (f' = 0 at both walls; not an
// eigenvector of the discrete operator): −∇²p = −(f''(x) f(y) + f(x) f''(y)).
double manufactured_error(int n) {
  const double h = 1.0 / n;
  MacGrid<2> g({n, n}, h);
  const PoissonLevel<2> A = build_fine_level<2>(g.n, g.solid);
  auto f = [](double x) { return x * x * x / 3 - x * x / 2; };
  auto f2 = [](double x) { return 2 * x - 1; };
  std::vector<double> b = A.vector(), exact = A.vector();
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = (i + 0.5) * h, y = (j + 0.5) * h;
      const std::ptrdiff_t c = A.padded({i, j});
      b[c] = -h * h * (f2(x) * f(y) + f(x) * f2(y));
      exact[c] = f(x) * f(y);
    }
  A.remove_null_space(b);
  const std::vector<double> p = solve_with<2>("mgpcg", A, b, 1e-13);
  return max_difference_mod_constant(A, p, exact);
}

TEST(Poisson, ManufacturedSolutionConvergesAtSecondOrder) {
  const double e1 = manufactured_error(16), e2 = manufactured_error(32), e3 = manufactured_error(64);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.15);
  EXPECT_NEAR(std::log2(e2 / e3), 2.0, 0.15);
}

TEST(Poisson, MultigridIterationsStayFlat2D) {
  int lo = 1000, hi = 0;
  for (int n : {32, 64, 128, 256}) {
    const PoissonLevel<2> A = plate_system(n, n);
    PoissonStats st;
    solve_with<2>("mgpcg", A, random_rhs(A, 7), 1e-6, &st);
    std::printf("mgpcg 2D %d^2: %d iterations, |r|/|b| = %.3g\n", n, st.iterations, st.relative_residual);
    EXPECT_LE(st.iterations, 12) << n;
    lo = std::min(lo, st.iterations);
    hi = std::max(hi, st.iterations);
  }
  EXPECT_LE(hi - lo, 3);
}

TEST(Poisson, MultigridIterationsStayFlat3D) {
  for (int n : {16, 32}) {
    MacGrid<3> g({n, n, n}, 1.0);
    test::add_cube(g);
    const PoissonLevel<3> A = build_fine_level<3>(g.n, g.solid);
    PoissonStats st;
    solve_with<3>("mgpcg", A, random_rhs(A, 9), 1e-6, &st);
    std::printf("mgpcg 3D %d^3: %d iterations, |r|/|b| = %.3g\n", n, st.iterations, st.relative_residual);
    EXPECT_LE(st.iterations, 12) << n;
  }
}

// The report's loop (§3.1 "压力的计算"), transcribed with 2D arrays.
TEST(Poisson, JacobiUndampedMatchesTheReportLoop) {
  const int nx = 20, ny = 16;
  MacGrid<2> g({nx, ny}, 1.0);
  test::add_plate(g);
  const PoissonLevel<2> A = build_fine_level<2>(g.n, g.solid);
  const std::vector<double> b = random_rhs(A, 2);
  std::vector<std::vector<double>> pressure(nx, std::vector<double>(ny, 0.0));
  auto solid = [&](int i, int j) { return g.solid_cell({i, j}); };
  int iterations = 0;
  for (int k = 0; k < 50; k++) {
    double maxResidual = 0.0;
    auto newPressure = pressure;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (solid(i, j)) continue;
        double pn = 0.0;
        int num = 0;
        if (j + 1 < ny && !solid(i, j + 1)) { pn += pressure[i][j + 1]; num++; }
        if (j - 1 >= 0 && !solid(i, j - 1)) { pn += pressure[i][j - 1]; num++; }
        if (i + 1 < nx && !solid(i + 1, j)) { pn += pressure[i + 1][j]; num++; }
        if (i - 1 >= 0 && !solid(i - 1, j)) { pn += pressure[i - 1][j]; num++; }
        if (num > 0) newPressure[i][j] = (b[A.padded({i, j})] + pn) / num;
        maxResidual = std::max(maxResidual, std::fabs(newPressure[i][j] - pressure[i][j]));
      }
    pressure = newPressure;
    iterations = k + 1;
    if (maxResidual < 1e-6) break;
  }
  PoissonStats st;
  const std::vector<double> x = solve_with<2>("jacobi_undamped", A, b, 1e-6, &st);
  EXPECT_EQ(st.iterations, iterations);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) EXPECT_NEAR(x[A.padded({i, j})], pressure[i][j], 1e-12);
}

TEST(Poisson, SameBitsForOneAndTwoThreads) {
  // Large enough (> kParallelCells) for the loops to run in parallel.
  const PoissonLevel<2> A = plate_system(320, 256);
  const std::vector<double> b = random_rhs(A, 4);
  for (const std::string name : {"jacobi_undamped", "jacobi", "sor", "cg", "mic_pcg", "mgpcg"}) {
    PoissonParams p;
    p.solver = name;
    p.max_iterations = 20;
    std::vector<double> x[2];
    PoissonStats st[2];
    for (int t = 0; t < 2; ++t) {
      ThreadScope scope(t + 1);
      auto s = make_poisson_solver<2>(p);
      s->setup(A);
      x[t] = A.vector();
      st[t] = s->solve(A, b, x[t]);
    }
    EXPECT_EQ(x[0], x[1]) << name;
    EXPECT_EQ(st[0].iterations, st[1].iterations) << name;
    EXPECT_EQ(st[0].relative_residual, st[1].relative_residual) << name;
  }
}

}  // namespace
}  // namespace lumiflow::euler
