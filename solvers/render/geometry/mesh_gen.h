// Generated meshes for tests and benchmarks.
//   uv_sphere(c, r, n_theta, n_phi): latitude/longitude tessellation, 2 n_phi (n_theta − 1)
//   triangles (poles as fans); n_theta = n_phi = 224 gives 99 904 triangles.
#pragma once
#include <cmath>
#include <numbers>
#include <vector>

#include "render/geometry/shapes.h"

namespace lumiflow::render {

inline std::vector<Triangle> uv_sphere(const Vec3& c, double r, int n_theta, int n_phi) {
  auto point = [&](int i, int j) {
    const double th = std::numbers::pi * i / n_theta, ph = 2 * std::numbers::pi * j / n_phi;
    return c + r * Vec3{std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)};
  };
  std::vector<Triangle> out;
  out.reserve(static_cast<std::size_t>(2 * n_theta * n_phi));
  for (int i = 0; i < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j) {
      const Vec3 a = point(i, j), b = point(i + 1, j), d = point(i, j + 1), e = point(i + 1, j + 1);
      if (i != 0) out.push_back(Triangle::from_vertices(a, e, d));
      if (i != n_theta - 1) out.push_back(Triangle::from_vertices(a, b, e));
    }
  return out;
}

}  // namespace lumiflow::render
