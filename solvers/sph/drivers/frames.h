// Particle frames: an orthographic view of the particles (2D: the plane; 3D: the side view
// along the second horizontal axis, far particles drawn first), each particle a disc
// coloured by the framework's ramp of density/5000 (DrawParticles2d.frag,
// docs/seed.md#fluid-display): x < 1/3 → (0, 3x, 1), x < 2/3 → (3x−1, 1, 2−3x), else (1, 3−3x, 0).
#pragma once
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "core/image.h"
#include "sph/wcsph/wcsph.h"
#include "view/particle_render.h"

namespace lumiflow::sph {

inline std::array<float, 3> density_ramp(double rho) {
  const double x = std::clamp(rho / 5000.0, 0.0, 1.0);
  if (x < 1.0 / 3.0) return {0.0f, static_cast<float>(3 * x), 1.0f};
  if (x < 2.0 / 3.0) return {static_cast<float>(3 * x - 1), 1.0f, static_cast<float>(2 - 3 * x)};
  return {1.0f, static_cast<float>(3 - 3 * x), 0.0f};
}

template <int Dim>
Image render_frame(const SphSolver<Dim>& s, int longest_side) {
  const WcsphParams& p = s.params();
  // Horizontal axis 0, vertical = the axis against gravity; depth = the remaining one (3D).
  const int up = s.up_axis();
  const int hor = up == 0 ? 1 : 0;
  const int depth = 3 - up - hor;
  const double w = p.box_hi[static_cast<std::size_t>(hor)] - p.box_lo[static_cast<std::size_t>(hor)];
  const double hgt = p.box_hi[static_cast<std::size_t>(up)] - p.box_lo[static_cast<std::size_t>(up)];
  const double scale = longest_side / std::max(w, hgt);
  const int W = std::max(1, static_cast<int>(std::lround(w * scale)));
  const int H = std::max(1, static_cast<int>(std::lround(hgt * scale)));
  Image img(W, H, 3, 1.0f);
  const auto& f = s.fluid();
  std::vector<std::size_t> order(f.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if constexpr (Dim == 3)
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return f.x[a][depth] > f.x[b][depth]; });
  (void)depth;
  const double rad = std::max(0.75, 0.5 * p.spacing * scale);
  const int ir = static_cast<int>(std::ceil(rad));
  for (std::size_t i : order) {
    const double px = (f.x[i][hor] - p.box_lo[static_cast<std::size_t>(hor)]) * scale;
    const double py = (p.box_hi[static_cast<std::size_t>(up)] - f.x[i][up]) * scale;  // row 0 at the top
    const auto c = density_ramp(f.rho[i]);
    const int cx = static_cast<int>(std::floor(px)), cy = static_cast<int>(std::floor(py));
    for (int y = cy - ir; y <= cy + ir; ++y)
      for (int x = cx - ir; x <= cx + ir; ++x) {
        if (x < 0 || y < 0 || x >= W || y >= H) continue;
        const double dx = x + 0.5 - px, dy = y + 0.5 - py;
        if (dx * dx + dy * dy > rad * rad) continue;
        for (int ch = 0; ch < 3; ++ch) img.at(x, y, ch) = c[static_cast<std::size_t>(ch)];
      }
  }
  return img;
}

// The fluid particles of a 3D run as spheres of sphere_radius × spacing, coloured by
// density_ramp(ρ); the container from the solver's box (view/particle_render.h).
inline Image render_particles(const SphSolver<3>& s, const view::ParticleRenderParams& p) {
  const WcsphParams& q = s.params();
  const auto& f = s.fluid();
  std::vector<view::SplatSphere> spheres(f.size());
  const double radius = p.sphere_radius * q.spacing;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto c = density_ramp(f.rho[i]);
    spheres[i] = {Vec3{f.x[i][0], f.x[i][1], f.x[i][2]}, radius, Vec3{c[0], c[1], c[2]}};
  }
  view::SplatShading sh = p.shading;
  sh.box_lo = Vec3{q.box_lo[0], q.box_lo[1], q.box_lo[2]};
  sh.box_hi = Vec3{q.box_hi[0], q.box_hi[1], q.box_hi[2]};
  sh.up_axis = s.up_axis();
  return view::splat_spheres(spheres, p.camera, sh).image;
}

// An animation frame (spec outputs.animations) as the still frames draw the run: the shaded
// render in 3D when `shaded` (the driver's key "render"), else the side view of render_frame.
template <int Dim>
Image animation_frame(const SphSolver<Dim>& s, int longest_side, bool shaded, const view::ParticleRenderParams& p) {
  if constexpr (Dim == 3)
    if (shaded) return render_particles(s, p);
  (void)shaded;
  (void)p;
  return render_frame(s, longest_side);
}

// What animation_frame shows, for the video's caption.
inline std::string animation_view(int dim, bool shaded) {
  return dim == 3 && shaded ? "the particles as shaded spheres through the render camera, coloured by density"
                            : "the particles from the side, coloured by density (the still frames' ramp)";
}

}  // namespace lumiflow::sph
