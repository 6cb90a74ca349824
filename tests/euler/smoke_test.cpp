// Smoke step oracles: buoyancy sign and magnitude (eq. (4)); hydrostatic rest through the full
// step; inviscid Taylor–Green energy loss per advection scheme; a 3D extruded 2D problem
// matches 2D; the restricted scalar advection is exact; 1 and 2 threads give the same bits;
// blow-ups and bad input are reported.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/blowup.h"
#include "core/parallel.h"
#include "euler/smoke/smoke_solver.h"

namespace lumiflow::euler {
namespace {

SmokeParams tight(double tol = 1e-10) {
  SmokeParams p;
  p.projection.poisson.tolerance = tol;
  return p;
}

TEST(Buoyancy, SignAndMagnitude) {
  Scene<2> sc;
  sc.size = {8, 8};
  SmokeParams p;
  for (double alpha : {500.0, 5000.0}) {
    p.alpha = alpha;
    SmokeSolver<2> s(sc, p);
    s.grid().density({3, 4}) = 1.0;
    s.grid().temperature({3, 4}) = 1.0;
    s.add_buoyancy();
    const double expect = p.dt * (-alpha * 0.5 + p.beta * 0.5);  // face values average two cells
    EXPECT_DOUBLE_EQ(s.grid().vel[1]({3, 4}), expect);
    EXPECT_DOUBLE_EQ(s.grid().vel[1]({3, 5}), expect);
    EXPECT_EQ(s.grid().vel[1]({3, 6}), 0.0);
    EXPECT_EQ(s.grid().vel[0]({3, 4}), 0.0);
    EXPECT_EQ(expect > 0, alpha < p.beta);  // hot smoke rises, heavy smoke sinks
  }
}

TEST(Smoke, HydrostaticRestThroughTheStep) {
  Scene<2> sc;
  sc.size = {20, 24};
  sc.solids.push_back({{5, 12}, {14, 12}});
  SmokeParams p = tight();
  p.alpha = 0;
  SmokeSolver<2> s(sc, p);
  std::fill(s.grid().temperature.data.begin(), s.grid().temperature.data.end(), 1.0);  // uniform buoyancy
  for (int k = 0; k < 5; ++k) s.step();
  EXPECT_LT(s.grid().max_speed(), 1e-8);
}

// Inviscid Taylor–Green vortex on [0, π]² with free-slip walls: a steady solution of Euler.
double taylor_green_energy_loss(const AdvectionParams& adv, int n, double T) {
  Scene<2> sc;
  sc.size = {n, n};
  sc.cell_size = std::numbers::pi / n;
  SmokeParams p = tight(1e-10);
  p.alpha = p.beta = 0;
  p.advection = adv;
  p.dt = 0.5 * sc.cell_size;  // CFL 0.5 for |u| ≤ 1
  SmokeSolver<2> s(sc, p);
  MacGrid<2>& g = s.grid();
  for (int a = 0; a < 2; ++a)
    for (std::ptrdiff_t id = 0; id < g.vel[a].count(); ++id) {
      const RVec<2> x = g.face_center(a, g.vel[a].coord(id));
      g.vel[a].data[static_cast<std::size_t>(id)] =
          a == 0 ? std::sin(x[0]) * std::cos(x[1]) : -std::cos(x[0]) * std::sin(x[1]);
    }
  s.enforce_walls();
  s.project();
  const double e0 = g.kinetic_energy();
  const int steps = static_cast<int>(std::lround(T / p.dt));
  for (int k = 0; k < steps; ++k) s.step();
  return (e0 - g.kinetic_energy()) / e0 / (steps * p.dt);  // relative loss per unit time
}

TEST(Smoke, TaylorGreenEnergyLossPerScheme) {
  AdvectionParams sl, rk2, mc, bfecc;
  rk2.backtrace = Backtrace::Rk2;
  mc.scheme = AdvectionScheme::MacCormack;
  mc.backtrace = Backtrace::Rk2;
  bfecc.scheme = AdvectionScheme::Bfecc;
  bfecc.backtrace = Backtrace::Rk2;
  const double l_sl = taylor_green_energy_loss(sl, 32, 0.5), l_sl64 = taylor_green_energy_loss(sl, 64, 0.5);
  const double l_rk2 = taylor_green_energy_loss(rk2, 32, 0.5), l_mc = taylor_green_energy_loss(mc, 32, 0.5);
  const double l_bfecc = taylor_green_energy_loss(bfecc, 32, 0.5);
  std::printf("Taylor-Green relative KE loss per unit time: SL 32² %.4f, SL 64² %.4f, SL+RK2 32² %.4f, "
              "MacCormack 32² %.5f, BFECC 32² %.5f\n",
              l_sl, l_sl64, l_rk2, l_mc, l_bfecc);
  EXPECT_GT(l_sl, 0.0);
  EXPECT_LT(l_sl64, 0.7 * l_sl);       // the loss is numerical: it falls with resolution
  EXPECT_LT(std::abs(l_mc), 0.5 * l_sl);  // MacCormack keeps much more energy
  EXPECT_LT(std::abs(l_bfecc), 0.5 * l_sl);  // and so does BFECC
}

TEST(Smoke, ExtrudedThreeDMatchesTwoD) {
  Scene<2> s2;
  s2.size = {24, 32};
  s2.sources.push_back({{8, 0}, {0.0, 1.0}, 1.0, 1.0});
  s2.solids.push_back({{6, 16}, {17, 16}});
  Scene<3> s3;
  s3.size = {24, 3, 32};  // x, extruded y, z up
  for (int j = 0; j < 3; ++j) s3.sources.push_back({{8, j, 0}, {0.0, 0.0, 1.0}, 1.0, 1.0});
  s3.solids.push_back({{6, 0, 16}, {17, 2, 16}});
  SmokeParams p = tight(1e-12);
  SmokeSolver<2> a(s2, p);
  SmokeSolver<3> b(s3, p);
  for (int k = 0; k < 20; ++k) {
    a.step();
    b.step();
  }
  double md = 0, dmax = 0;
  for (int k = 0; k < 32; ++k)
    for (int i = 0; i < 24; ++i)
      for (int j = 0; j < 3; ++j) {
        md = std::max(md, std::abs(a.grid().density({i, k}) - b.grid().density({i, j, k})));
        dmax = std::max(dmax, a.grid().density({i, k}));
      }
  EXPECT_GT(dmax, 0.1);
  EXPECT_LT(md, 1e-6);
  EXPECT_LT(b.grid().vel[1].data.size() > 0 ? b.grid().max_speed() : 0.0, 1e3);
  double vy = 0;
  for (double v : b.grid().vel[1].data) vy = std::max(vy, std::abs(v));
  EXPECT_LT(vy, 1e-9);
}

TEST(Smoke, RestrictedScalarAdvectionIsExact) {
  const Scene<2> sc = seed_scene<2>({48, 48});
  SmokeParams on, off;
  off.restrict_scalars = false;
  SmokeSolver<2> a(sc, on), b(sc, off);
  for (int k = 0; k < 30; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.grid().density.data, b.grid().density.data);
  EXPECT_EQ(a.grid().temperature.data, b.grid().temperature.data);
  EXPECT_LT(a.last_scalar_cells(), b.last_scalar_cells());
}

// Every skip of SmokeParams::skips only leaves out work whose result is known: density and
// velocity are the same bits with the skip on and off (α = β = 0 for the buoyancy and
// temperature skips, a scene with and one without solids for the solid skip).
TEST(Smoke, SkippedWorkIsExact) {
  for (int scene = 0; scene < 3; ++scene) {
    const Scene<2> sc = seed_scene<2>({40, 40}, 0.5, /*solids=*/scene != 2);
    SmokeParams on;
    if (scene == 0) on.alpha = on.beta = 0.0;
    SmokeParams off = on;
    off.skips.buoyancy = off.skips.temperature = off.skips.solids = false;
    SmokeSolver<2> a(sc, on), b(sc, off);
    for (int k = 0; k < 25; ++k) {
      a.step();
      b.step();
    }
    EXPECT_EQ(a.grid().density.data, b.grid().density.data) << scene;
    for (int ax = 0; ax < 2; ++ax) EXPECT_EQ(a.grid().vel[ax].data, b.grid().vel[ax].data) << scene;
    double mass = 0.0;
    for (double d : a.grid().density.data) mass += d;
    EXPECT_GT(mass, 1.0) << scene;  // smoke moved in: the comparison is not of empty grids
  }
}

TEST(Smoke, SameBitsForOneAndTwoThreads) {
  for (const std::string solver : {"mgpcg", "jacobi_undamped"}) {
    const Scene<3> sc = seed_scene<3>({40, 44, 44});  // > kParallelCells: the loops run in parallel
    SmokeParams p;
    p.projection.poisson.solver = solver;
    std::vector<double> d1, d2, w1, w2;
    double div1 = 0, div2 = 0;
    {
      ThreadScope t(1);
      SmokeSolver<3> s(sc, p);
      for (int k = 0; k < 3; ++k) div1 = s.step().projection.max_divergence_after;
      d1 = s.grid().density.data;
      w1 = s.grid().vel[2].data;
    }
    {
      ThreadScope t(2);
      SmokeSolver<3> s(sc, p);
      for (int k = 0; k < 3; ++k) div2 = s.step().projection.max_divergence_after;
      d2 = s.grid().density.data;
      w2 = s.grid().vel[2].data;
    }
    EXPECT_EQ(d1, d2) << solver;
    EXPECT_EQ(w1, w2) << solver;
    EXPECT_EQ(div1, div2) << solver;
  }
}

// The seed's 2D grid, its step forced onto 2 threads (serial_cells = 0; by default a 2D grid
// up to 128² steps on one thread): the same bits as one thread.
TEST(Smoke, SameBitsForOneAndTwoThreads2D) {
  const Scene<2> sc = seed_scene<2>({100, 100});
  SmokeParams p;
  p.serial_cells = 0;
  std::vector<double> d[2], v[2];
  for (int t = 0; t < 2; ++t) {
    ThreadScope scope(t + 1);
    SmokeSolver<2> s(sc, p);
    for (int k = 0; k < 5; ++k) s.step();
    d[t] = s.grid().density.data;
    v[t] = s.grid().vel[1].data;
  }
  EXPECT_EQ(d[0], d[1]);
  EXPECT_EQ(v[0], v[1]);
}

TEST(Smoke, BlowUpNamesStepAndPhase) {
  SmokeParams p;
  p.max_speed = 0.5;  // the buoyancy of the seed scene exceeds this at once
  SmokeSolver<2> s(seed_scene<2>({32, 32}), p);
  try {
    for (int k = 0; k < 100; ++k) s.step();
    FAIL() << "no blow-up";
  } catch (const BlowUpError& e) {
    EXPECT_EQ(e.phase(), "buoyancy");
    EXPECT_GE(e.step(), 0);
  }
  SmokeSolver<2> n(seed_scene<2>({16, 16}), SmokeParams{});
  n.grid().temperature({5, 5}) = std::nan("");  // reaches the velocity through eq. (4)
  try {
    n.step();
    FAIL() << "no blow-up";
  } catch (const BlowUpError& e) {
    EXPECT_EQ(e.step(), 0);
    EXPECT_NE(e.cause().find("non-finite"), std::string::npos);
  }
}

Scene<2> read_scene2(const Json& j) {
  ParamReader r(j);
  Scene<2> s;
  s.read(r);
  r.finish();
  return s;
}

TEST(Smoke, BadInputIsAParamError) {
  EXPECT_THROW(read_scene2(Json::parse(R"({"size": [0, 10]})")), ParamError);
  EXPECT_THROW(read_scene2(Json::parse(R"({"size": [10, -3]})")), ParamError);
  EXPECT_THROW(read_scene2(Json::parse(R"({"size": [10, 10], "cell_size": 0})")), ParamError);
  EXPECT_THROW(read_scene2(Json::parse(R"({"size": [10, 10], "sources": [{"cell": [10, 0]}]})")), ParamError);
  EXPECT_THROW(read_scene2(Json::parse(R"({"size": [10, 10], "solids": [{"lo": [3, 3], "hi": [2, 4]}]})")), ParamError);
  EXPECT_NO_THROW(read_scene2(Json::parse(R"({"size": [10, 10], "sources": [{"cell": [3, 0], "velocity": [0, 1]}]})")));
  auto read_params = [](const char* text) {
    const Json j = Json::parse(text);
    ParamReader r(j);
    SmokeParams p;
    p.read(r);
    r.finish();
  };
  EXPECT_THROW(read_params(R"({"dt": 0})"), ParamError);
  EXPECT_THROW(read_params(R"({"dt": "fast"})"), ParamError);
  EXPECT_THROW(read_params(R"({"projection": {"solver": "magic"}})"), ParamError);
  EXPECT_THROW(read_params(R"({"advection": {"scheme": "bfecc2"}})"), ParamError);
  EXPECT_NO_THROW(read_params(R"({"dt": 0.02, "projection": {"solver": "mic_pcg", "compatible_rhs": false}})"));
}

}  // namespace
}  // namespace lumiflow::euler
