#include "euler/experiments/volume_render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/parallel.h"
#include "render/scene/box_outline.h"

namespace lumiflow::euler {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

render::CameraDesc default_volume_camera(const IVec<3>& cells, double h) {
  const double az = 35.0 * std::numbers::pi / 180.0, el = 20.0 * std::numbers::pi / 180.0;
  const Vec3 towards{-std::cos(el) * std::cos(az), -std::cos(el) * std::sin(az), std::sin(el)};
  const Vec3 size{cells[0] * h, cells[1] * h, cells[2] * h};
  return render::frame_box(Vec3(0.0), size, towards, Vec3{0.0, 0.0, 1.0}, 40.0, 256, 256);
}

VolumeSample march_ray(const MacGrid<3>& g, const render::Ray& ray, const VolumeRenderParams& p,
                       double outline_half_width_per_distance) {
  VolumeSample out;
  const Vec3 lo(0.0);
  const RVec<3> size = g.domain_size();
  const Vec3 hi{size[0], size[1], size[2]};
  render::BoxOutline::Hit edge;
  if (outline_half_width_per_distance > 0.0)
    edge = render::BoxOutline(lo, hi, ray.o).find(ray, outline_half_width_per_distance);
  if (edge.hit && edge.front) {
    out.radiance = p.outline;  // a near edge, in front of everything in the box
    return out;
  }
  const Vec3& o = ray.o;
  const Vec3& d = ray.d;
  // Slab test (Kay & Kajiya), remembering the axis through whose face the ray enters.
  double t_in = 0.0, t_out = kInf;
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
  IVec<3> c;
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>(std::floor(start[a] / g.h)), 0, g.n[a] - 1);
  if (outside) c[entry_axis] = d[entry_axis] > 0.0 ? 0 : g.n[entry_axis] - 1;
  IVec<3> step;
  for (int a = 0; a < 3; ++a) step[a] = d[a] > 0.0 ? 1 : (d[a] < 0.0 ? -1 : 0);
  // Distance along the ray to the next face crossed on axis a, from the cell index (no
  // accumulated increments).
  auto next_face = [&](int a) {
    if (step[a] == 0) return kInf;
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

Image volume_image(const MacGrid<3>& g, const VolumeRenderParams& p) {
  const render::Camera cam(p.camera);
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

}  // namespace lumiflow::euler
