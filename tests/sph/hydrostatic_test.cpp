// Hydrostatic tank with wall particles (Akinci et al. 2012): a 2D column of water at rest
// in a closed box, B from c0 = 20 m/s, Müller-form viscosity. The column starts at ρ0 and
// drops by its compression; the drag `damping` removes that energy during the first part
// (the acoustic mode is barely damped by viscosity), then the tank runs free. After that,
// (1) the fluid is at rest, (2) the pressure follows ρ g (H − y), i.e. the weight of the fluid
// above per unit area, below the free-surface layer: layer-averaged within 15 % rms of ρgH
// in 2D (h = 2dx, spiky; the SPH gradient on the lattice is S = 0.886 of the true one) and
// within 6 % once divided by S; 3D within 6 %; (3) the density error stays below the weak-compressibility bound, and (4) no
// particle has entered the wall. Same in 3D on a coarse column.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>
#include <array>

#include "sph/wcsph/wcsph.h"
#include "tank_scene.h"

namespace lumiflow::sph {
namespace {

struct TankResult {
  double rms_speed, particle_rms_error, profile_rms_error, profile_max_error, density_error, min_height;
};

template <int Dim>
TankResult settle_tank(double width, double height, double spacing, double t_end, bool use_lattice_correction) {
  WcsphParams p = closed_tank<Dim>(width, height, spacing, 2.0);
  p.pressure_scale = PressureScale::SoundSpeed;
  p.sound_speed = 20.0;
  p.viscosity = 20.0;  // ν = 0.02 m²/s
  p.damping = 10.0;    // 1/s, switched off for the last third of the run
  p.time_step = TimeStepRule::Cfl;
  p.dt = 1e-3;
  p.density_kernel = KernelKind::Poly6;
  p.pressure_kernel = KernelKind::Spiky;
  Wcsph<Dim> s(p, 0);
  while (s.time() < 2.0 * t_end / 3.0) s.step();
  s.set_damping(0.0);
  while (s.time() < t_end) s.step();
  s.update_density();
  const auto& f = s.fluid();
  double H = 0;
  for (const auto& x : f.x) H = std::max(H, x[1]);
  H += 0.5 * spacing;  // the free surface is half a spacing above the top layer
  const double scale = p.rho0 * 9.81 * height;
  // On a lattice of spacing dx the SPH gradient of a linear field is the true gradient times
  // S = −Σ_j V x_j ∂W/∂x(x_j) (1 for a continuous integral): spiky at h = 2dx gives S = 0.886
  // in 2D and 0.956 in 3D, so the pressure must rise 1/S times faster than ρg to hold the fluid.
  const Kernel<Dim> wp(p.pressure_kernel, p.h);
  double S = 0;
  {
    const int m = 3;
    std::array<int, Dim> c{};
    for (int a = 0; a < Dim; ++a) c[a] = -m;
    while (true) {
      Vec<Dim> x;
      for (int a = 0; a < Dim; ++a) x[a] = c[a] * spacing;
      S -= std::pow(spacing, Dim) * x[0] * wp.gradient(x, length(x))[0];
      int a = 0;
      while (a < Dim && ++c[a] > m) c[a++] = -m;
      if (a == Dim) break;
    }
  }
  const double correction = use_lattice_correction ? 1.0 / S : 1.0;
  // Per particle, and averaged over horizontal layers one spacing thick (the profile).
  double se = 0, me = 0, miny = 1e300;
  int n = 0;
  std::vector<double> layer_p(200, 0.0), layer_ref(200, 0.0);
  std::vector<int> layer_n(200, 0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    miny = std::min(miny, f.x[i][1]);
    if (f.x[i][1] > H - 2 * p.h) continue;  // the free-surface layer has a kernel deficit
    // The weight of the fluid above per unit area (the hydrostatic pressure whatever the
    // compression): particles above, plus half of those in the same layer.
    double above = 0;
    for (std::size_t j = 0; j < f.size(); ++j) {
      const double dy = f.x[j][1] - f.x[i][1];
      above += dy > 0.5 * spacing ? 1.0 : (dy >= -0.5 * spacing ? 0.5 : 0.0);
    }
    const double ref = correction * 9.81 * f.mass * above / std::pow(width, Dim - 1);
    const double e = (f.p[i] - ref) / scale;
    se += e * e;
    ++n;
    const auto L = static_cast<std::size_t>(std::floor(f.x[i][1] / spacing));
    layer_p[L] += f.p[i];
    layer_ref[L] += ref;
    ++layer_n[L];
  }
  double le = 0;
  int ln = 0;
  for (std::size_t L = 0; L < layer_p.size(); ++L)
    if (layer_n[L] > 0) {
      const double e = (layer_p[L] - layer_ref[L]) / layer_n[L] / scale;
      le += e * e;
      me = std::max(me, std::abs(e));
      ++ln;
    }
  const double vrms = std::sqrt(2 * s.kinetic_energy() / (f.mass * static_cast<double>(f.size())));
  return {vrms, std::sqrt(se / n), std::sqrt(le / ln), me, s.mean_density_error(), miny};
}

void print(const char* name, const TankResult& r) {
  std::printf("%s: rms speed %.2e m/s, pressure error (of rho g H): profile rms %.4f max %.4f, per particle rms %.4f;"
              " mean density error %.2e\n",
              name, r.rms_speed, r.profile_rms_error, r.profile_max_error, r.particle_rms_error, r.density_error);
}

TEST(Hydrostatic, TankWithBoundaryParticles2D) {
  const TankResult raw = settle_tank<2>(0.4, 0.4, 0.02, 1.5, false);
  print("2D tank (reference rho g (H - y))", raw);
  EXPECT_LT(raw.profile_rms_error, 0.15);  // measured 0.114: the lattice gradient deficit 1/S − 1 = 0.128
  const TankResult r = settle_tank<2>(0.4, 0.4, 0.02, 1.5, true);
  print("2D tank (reference / S)", r);
  EXPECT_LT(r.rms_speed, 0.015);  // measured 0.0067
  EXPECT_LT(r.profile_rms_error, 0.06);
  EXPECT_LT(r.profile_max_error, 0.10);
  EXPECT_LT(r.particle_rms_error, 0.10);
  EXPECT_LT(r.density_error, 0.02);
  EXPECT_GT(r.min_height, 0.0);  // nobody inside the floor's wall particles
}

TEST(Hydrostatic, TankWithBoundaryParticles3D) {
  const TankResult raw = settle_tank<3>(0.2, 0.2, 0.025, 0.9, false);
  print("3D tank (reference rho g (H - y))", raw);
  EXPECT_LT(raw.profile_rms_error, 0.06);  // measured 0.035
  const TankResult r = settle_tank<3>(0.2, 0.2, 0.025, 0.9, true);
  print("3D tank (reference / S)", r);
  EXPECT_LT(r.rms_speed, 0.04);  // measured 0.023
  EXPECT_LT(r.profile_rms_error, 0.06);
  EXPECT_LT(r.particle_rms_error, 0.2);
  EXPECT_LT(r.density_error, 0.03);
  EXPECT_GT(r.min_height, 0.0);
}

}  // namespace
}  // namespace lumiflow::sph
