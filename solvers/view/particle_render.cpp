#include "view/particle_render.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/parallel.h"
#include "view/box_outline.h"

namespace lumiflow::view {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct PixelRect {
  int x0 = 0, x1 = -1, y0 = 0, y1 = -1;  // inclusive; empty when x1 < x0 or y1 < y0
};

// The pixels whose centres may see the sphere: the bounding rectangle of the projections of
// its bounding cube's corners (the projection of the convex cube contains the sphere's).
PixelRect screen_rect(const Camera& cam, const SplatSphere& s) {
  const int W = cam.width(), H = cam.height();
  double s_lo = kInf, s_hi = -kInf, t_lo = kInf, t_hi = -kInf;
  for (int corner = 0; corner < 8; ++corner) {
    Vec3 q = s.centre;
    for (int a = 0; a < 3; ++a) q[a] += (corner >> a & 1) ? s.radius : -s.radius;
    const Camera::Projection pr = cam.project(q);
    if (!(pr.depth > 0.0)) return {};  // at or behind the camera plane: skipped
    s_lo = std::min(s_lo, pr.s);
    s_hi = std::max(s_hi, pr.s);
    t_lo = std::min(t_lo, pr.t);
    t_hi = std::max(t_hi, pr.t);
  }
  // Pixel x has its centre at s = (x + ½)/W, row y at t = (H − 1 − y + ½)/H; one pixel of
  // margin against rounding (the ray–sphere test decides). The bounds are clamped in floating
  // point before the conversion: a sphere just in front of the camera plane projects to
  // coordinates beyond any int (the rectangle is the same: empty or cut to the image).
  auto pixel = [](double v, int lo, int hi) { return static_cast<int>(v > lo ? (v < hi ? v : hi) : lo); };
  PixelRect r;
  r.x0 = pixel(std::floor(s_lo * W - 0.5) - 1, 0, W);
  r.x1 = pixel(std::ceil(s_hi * W - 0.5) + 1, -1, W - 1);
  r.y0 = pixel(std::floor(H - 0.5 - t_hi * H) - 1, 0, H);
  r.y1 = pixel(std::ceil(H - 0.5 - t_lo * H) + 1, -1, H - 1);
  return r;
}

// The inside face of the container through which the ray leaves it, as a colour and distance.
bool container_pixel(const Ray& ray, const SplatShading& sh, Vec3& colour, double& depth) {
  double t_in = 0.0, t_out = kInf;
  int exit_axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (ray.d[a] == 0.0) {
      if (ray.o[a] < sh.box_lo[a] || ray.o[a] > sh.box_hi[a]) return false;
      continue;
    }
    double t0 = (sh.box_lo[a] - ray.o[a]) / ray.d[a], t1 = (sh.box_hi[a] - ray.o[a]) / ray.d[a];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    if (t1 < t_out) {
      t_out = t1;
      exit_axis = a;
    }
  }
  if (!(t_out > t_in) || exit_axis < 0) return false;
  const Vec3 q = ray.at(t_out);
  depth = t_out;
  if (exit_axis == sh.up_axis && ray.d[exit_axis] < 0.0) {
    int parity = 0;
    for (int a = 0; a < 3; ++a)
      if (a != sh.up_axis) parity += static_cast<int>(std::floor((q[a] - sh.box_lo[a]) / sh.floor_tile));
    colour = Vec3((parity & 1) ? 0.80 : 0.86);
  } else {
    colour = Vec3(0.93);
  }
  return true;
}

}  // namespace

SplatImage splat_spheres(const std::vector<SplatSphere>& spheres, const CameraDesc& camera,
                         const SplatShading& sh) {
  const Camera cam(camera);
  const int W = cam.width(), H = cam.height();
  const std::size_t npix = static_cast<std::size_t>(W) * static_cast<std::size_t>(H);
  SplatImage out;
  out.image = Image(W, H, 3);
  out.depth.assign(npix, kInf);
  out.particle.assign(npix, -1);
  std::vector<Vec3> dirs(npix);
  const double fov = std::clamp(camera.fov_deg, 20.0, 160.0) * std::numbers::pi / 180.0;
  const double half_width_per_distance = std::tan(0.5 * fov) / H;  // a line one pixel wide
  const BoxOutline outline(sh.box_lo, sh.box_hi, camera.position);
  std::vector<Vec3> colour(npix, sh.background);
  std::vector<double> zbuf(npix, kInf);
  parallel_for(H, [&](std::ptrdiff_t y) {
    for (int x = 0; x < W; ++x) {
      const std::size_t px = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
      const Ray ray = cam.shoot((x + 0.5) / W, (H - 1 - static_cast<int>(y) + 0.5) / H);
      dirs[px] = ray.d;
      if (sh.container) {
        Vec3 c;
        double t;
        if (container_pixel(ray, sh, c, t)) {
          colour[px] = c;
          zbuf[px] = t;
        }
        // The far and silhouette edges (never the near ones, which would cross the fluid).
        const BoxOutline::Hit e = outline.find(ray, half_width_per_distance);
        if (e.hit && !e.front) {
          colour[px] = Vec3(0.6);
          zbuf[px] = e.t;
        }
      }
    }
  });

  // Screen rectangles (each in its own slot), then the spheres of each band in index order.
  std::vector<PixelRect> rects(spheres.size());
  parallel_for(static_cast<std::ptrdiff_t>(spheres.size()),
               [&](std::ptrdiff_t i) { rects[static_cast<std::size_t>(i)] = screen_rect(cam, spheres[static_cast<std::size_t>(i)]); });
  const int bands = (H + kSplatBand - 1) / kSplatBand;
  std::vector<std::vector<int>> in_band(static_cast<std::size_t>(bands));
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const PixelRect& r = rects[i];
    if (r.x1 < r.x0 || r.y1 < r.y0) continue;
    for (int b = r.y0 / kSplatBand; b <= r.y1 / kSplatBand; ++b) in_band[static_cast<std::size_t>(b)].push_back(static_cast<int>(i));
  }
  const Vec3 l = normalize(sh.light_direction);
  const Vec3 o = camera.position;
  parallel_for_dynamic(bands, [&](std::ptrdiff_t b) {
    const int y_lo = static_cast<int>(b) * kSplatBand, y_hi = std::min(H, y_lo + kSplatBand) - 1;
    for (int i : in_band[static_cast<std::size_t>(b)]) {
      const SplatSphere& s = spheres[static_cast<std::size_t>(i)];
      const PixelRect& r = rects[static_cast<std::size_t>(i)];
      const Vec3 oc = o - s.centre;
      const double cc = dot(oc, oc) - s.radius * s.radius;
      for (int y = std::max(r.y0, y_lo); y <= std::min(r.y1, y_hi); ++y)
        for (int x = r.x0; x <= r.x1; ++x) {
          const std::size_t px = static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x);
          const Vec3& d = dirs[px];
          const double bq = dot(oc, d);
          const double disc = bq * bq - cc;
          if (disc < 0.0) continue;
          const double t = -bq - std::sqrt(disc);
          if (!(t > 0.0) || !(t < zbuf[px])) continue;
          zbuf[px] = t;
          const Vec3 n = (oc + t * d) / s.radius;
          colour[px] = (sh.ambient + (1.0 - sh.ambient) * std::max(0.0, dot(n, l))) * s.colour;
          out.depth[px] = t;
          out.particle[px] = i;
        }
    }
  });
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const Vec3& c = colour[static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x)];
      for (int ch = 0; ch < 3; ++ch) out.image.at(x, y, ch) = static_cast<float>(std::clamp(c[ch], 0.0, 1.0));
    }
  return out;
}

CameraDesc default_particle_camera(const Vec3& box_lo, const Vec3& box_hi, int up_axis, int size) {
  const int h0 = up_axis == 0 ? 1 : 0, h1 = 3 - up_axis - h0;
  const double az = 45.0 * std::numbers::pi / 180.0, el = 30.0 * std::numbers::pi / 180.0;
  Vec3 towards(0.0), up(0.0);
  towards[h0] = std::cos(el) * std::sin(az);
  towards[h1] = -std::cos(el) * std::cos(az);
  towards[up_axis] = std::sin(el);
  up[up_axis] = 1.0;
  return frame_box(box_lo, box_hi, towards, up, 40.0, size, size);
}

}  // namespace lumiflow::view
