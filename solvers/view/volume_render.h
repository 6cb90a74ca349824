// Volume rendering of a 3D smoke grid through the renderer's pinhole camera
// (Camera, NRenderer semantics): emission–absorption of the density, solid cells
// opaque and Lambert-shaded, the grid box's edges drawn as thin lines.
//
// World coordinates are the grid's: cell c spans [c·h, (c+1)·h] on every axis, z up.
// For each pixel (x, y) (row 0 at the top) one ray through the pixel centre,
// camera.shoot((x + ½)/W, (H − 1 − y + ½)/H), enters and leaves the grid's bounding box by the
// slab test and is then walked cell by cell with a 3D DDA (Amanatides & Woo 1987), which
// visits every cell the ray crosses with the exact length of the chord in it. The density is
// piecewise constant per cell, so the march is exact (no step size): with extinction σ per
// unit density and length, emission equal to absorption (white smoke), a chord of length s in
// a cell of density ρ has optical depth τ = σ ρ s and
//   L += T (1 − e^{−τ}) · smoke,   T ← T e^{−τ},
// i.e. L = ∫ σρ(s) e^{−∫₀ˢ σρ} ds, and the pixel is L + T · (what the ray ends on): the first
// solid cell it enters (the cube, colour `solid` × (ambient + (1 − ambient) max(0, n·l)) with
// n the normal of the cell face the ray came through), the far box edge (outline) or the
// background. Negative densities (interpolation undershoot) count as 0.
//
// Parameters (VolumeRenderParams, defaults):
//   camera           default_volume_camera(n, h): a 3/4 view, see there
//   extinction       1.0           σ per unit density and length (the previous image's)
//   smoke            (1, 1, 1)     emitted colour per unit absorbed
//   background       (0, 0, 0)     black
//   solid            (0, 1, 0)     green, the framework's solid colour
//   light_direction  (−0.5, −0.8, 1) towards the directional light (normalised)
//   ambient          0.3
//   outline_pixels   1.5           width of the box edges in pixels (0: none); the near edges
//                                  are drawn over the smoke, the far ones behind it
//   outline          (0.4, 0.4, 0.4)
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/image.h"
#include "core/parallel.h"
#include "core/vec.h"
#include "view/box_outline.h"
#include "view/camera.h"

namespace lumiflow::view {

struct VolumeRenderParams {
  CameraDesc camera;
  double extinction = 1.0;
  Vec3 smoke{1.0, 1.0, 1.0};
  Vec3 background{0.0, 0.0, 0.0};
  Vec3 solid{0.0, 1.0, 0.0};
  Vec3 light_direction{-0.5, -0.8, 1.0};
  double ambient = 0.3;
  double outline_pixels = 1.5;
  Vec3 outline{0.4, 0.4, 0.4};
};

// What one ray sees.
struct VolumeSample {
  Vec3 radiance;              // the pixel colour
  double transmittance = 1;   // T from the box entry to where the ray ends (solid or exit)
  double optical_depth = 0;   // ∫ σρ ds over that part
  bool hit_solid = false;
  Vec3 normal;                // hit_solid: the face normal, pointing against the ray
  double t_hit = 0;           // hit_solid: distance to the solid face
  int cells = 0;              // fluid cells visited
};

// The default camera for a grid of `cells` cells of size h: frame_box of the grid box
// seen from azimuth 35° (from −x towards −y) and 20° above the horizontal, z up, 40° vertical
// field of view, 256×256 pixels.
CameraDesc default_volume_camera(const Vec<3, int>& cells, double h);

// One ray (unit direction) through `g`, a 3D grid of cubic cells with n[3], h, solid[],
// cell_index(c), density(c) and domain_size() (euler::MacGrid<3>). `outline_half_width_per_distance`:
// half the outline width in world units per unit distance from the ray origin (0: no outline).
// The RGB image, rows in parallel (each pixel is a function of its index alone: the same bits
// for any thread count).
template <class Grid>
VolumeSample march_ray(const Grid& g, const Ray& ray, const VolumeRenderParams& p,
                       double outline_half_width_per_distance = 0.0) {
  VolumeSample out;
  const Vec3 lo(0.0);
  const auto size = g.domain_size();
  const Vec3 hi{size[0], size[1], size[2]};
  BoxOutline::Hit edge;
  if (outline_half_width_per_distance > 0.0)
    edge = BoxOutline(lo, hi, ray.o).find(ray, outline_half_width_per_distance);
  if (edge.hit && edge.front) {
    out.radiance = p.outline;  // a near edge, in front of everything in the box
    return out;
  }
  const Vec3& o = ray.o;
  const Vec3& d = ray.d;
  // Slab test (Kay & Kajiya), remembering the axis through whose face the ray enters.
  double t_in = 0.0, t_out = kInfinity;
  int entry_axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) t_out = -1.0;  // parallel to the slab and outside it
      continue;
    }
    double t0 = (lo[a] - o[a]) / d[a], t1 = (hi[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_in) {
      t_in = t0;
      entry_axis = a;
    }
    t_out = std::min(t_out, t1);
  }
  if (!(t_out > t_in)) {
    out.radiance = edge.hit ? p.outline : p.background;  // a silhouette edge or nothing
    return out;
  }
  const bool outside = entry_axis >= 0;  // else the camera is inside the box

  // The first cell; on the entry face its index is set exactly, not from rounding.
  const Vec3 start = ray.at(t_in);
  Vec<3, int> c;
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>(std::floor(start[a] / g.h)), 0, g.n[a] - 1);
  if (outside) c[entry_axis] = d[entry_axis] > 0.0 ? 0 : g.n[entry_axis] - 1;
  Vec<3, int> step;
  for (int a = 0; a < 3; ++a) step[a] = d[a] > 0.0 ? 1 : (d[a] < 0.0 ? -1 : 0);
  // Distance along the ray to the next face crossed on axis a, from the cell index (no
  // accumulated increments).
  auto next_face = [&](int a) {
    if (step[a] == 0) return kInfinity;
    const double face = (step[a] > 0 ? c[a] + 1 : c[a]) * g.h;
    return (face - o[a]) / d[a];
  };
  Vec3 t_next{next_face(0), next_face(1), next_face(2)};

  double t = t_in, tau = 0.0, T = 1.0;
  Vec3 L(0.0);
  int last_axis = entry_axis;
  const int max_cells = g.n[0] + g.n[1] + g.n[2] + 3;
  for (int visited = 0; visited < max_cells; ++visited) {
    if (g.solid[static_cast<std::size_t>(g.cell_index(c))]) {
      out.hit_solid = true;
      out.t_hit = t;
      if (last_axis >= 0) {
        out.normal = Vec3(0.0);
        out.normal[last_axis] = -static_cast<double>(step[last_axis]);
      } else {
        out.normal = -d;  // the camera sits in a solid cell
      }
      break;
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (t_next[a] < t_next[axis]) axis = a;
    const double t_end = std::min(t_next[axis], t_out);
    const double dtau = p.extinction * std::max(0.0, g.density(c)) * std::max(0.0, t_end - t);
    L += (T * -std::expm1(-dtau)) * p.smoke;
    T *= std::exp(-dtau);
    tau += dtau;
    ++out.cells;
    if (t_next[axis] >= t_out) break;
    c[axis] += step[axis];
    if (c[axis] < 0 || c[axis] >= g.n[axis]) break;
    t = t_next[axis];
    t_next[axis] = next_face(axis);
    last_axis = axis;
  }
  out.transmittance = T;
  out.optical_depth = tau;
  Vec3 behind = p.background;
  if (out.hit_solid) {
    const Vec3 l = normalize(p.light_direction);
    behind = (p.ambient + (1.0 - p.ambient) * std::max(0.0, dot(out.normal, l))) * p.solid;
  } else if (edge.hit) {
    behind = p.outline;  // a far or silhouette edge, seen through the smoke
  }
  out.radiance = L + T * behind;
  return out;
}

template <class Grid>
Image volume_image(const Grid& g, const VolumeRenderParams& p) {
  const Camera cam(p.camera);
  const int W = cam.width(), H = cam.height();
  const double fov = std::clamp(p.camera.fov_deg, 20.0, 160.0) * std::numbers::pi / 180.0;
  const double half_width_per_distance = 0.5 * p.outline_pixels * 2.0 * std::tan(0.5 * fov) / H;
  Image im(W, H, 3);
  parallel_for(H, [&](std::ptrdiff_t y) {
    const int row = static_cast<int>(y);
    const double t = (H - 1 - row + 0.5) / H;
    for (int x = 0; x < W; ++x) {
      const VolumeSample s = march_ray(g, cam.shoot((x + 0.5) / W, t), p, half_width_per_distance);
      for (int ch = 0; ch < 3; ++ch) im.at(x, row, ch) = static_cast<float>(std::clamp(s.radiance[ch], 0.0, 1.0));
    }
  });
  return im;
}

}  // namespace lumiflow::view
