// Closed-form ray intersections of the three NRenderer primitives.
//
//   sphere         |o + t d − c|² = r²: near root first, then the far root (NRenderer order);
//                  normal (p − c)/r, outward whichever side the ray starts on
//   triangle       Möller & Trumbore 1997, two-sided; normal = the unit normal given in the
//                  scene (NRenderer takes it from the file) or the winding normal
//   parallelogram  "Plane" in NRenderer: p + a u + b v, a, b ∈ [0, 1]; plane of u × v,
//                  normal = the unit normal given in the scene, never flipped toward the ray
// Each function returns the parameter t in (t_min, t_max) of the nearest hit, or a
// negative number when there is none.
#pragma once
#include <cmath>

#include "render/view_types.h"

namespace lumiflow::render {

struct Sphere {
  Vec3 centre;
  double radius = 1.0;
  Aabb bounds() const {
    Aabb b;
    b.expand(centre - Vec3(radius));
    b.expand(centre + Vec3(radius));
    return b;
  }
};

struct Triangle {
  Vec3 v0, e1, e2;  // v1 = v0 + e1, v2 = v0 + e2
  Vec3 normal;      // unit
  static Triangle from_vertices(const Vec3& a, const Vec3& b, const Vec3& c) {
    return {a, b - a, c - a, normalize(cross(b - a, c - a))};
  }
  Aabb bounds() const {
    Aabb b;
    b.expand(v0);
    b.expand(v0 + e1);
    b.expand(v0 + e2);
    return b;
  }
};

struct Parallelogram {
  Vec3 corner, u, v;
  Vec3 normal;      // unit, from the scene
  Vec3 plane_n;     // unit u × v (the plane the hit test uses)
  Vec3 w;           // (u × v) / |u × v|², for the barycentric coordinates
  static Parallelogram make(const Vec3& corner, const Vec3& u, const Vec3& v, const Vec3& normal) {
    const Vec3 n = cross(u, v);
    return {corner, u, v, normalize(normal), normalize(n), n / dot(n, n)};
  }
  Aabb bounds() const {
    Aabb b;
    b.expand(corner);
    b.expand(corner + u);
    b.expand(corner + v);
    b.expand(corner + u + v);
    return b;
  }
  double area() const { return length(cross(u, v)); }
};

inline double intersect_sphere(const Sphere& s, const Ray& r, double t_min, double t_max) {
  // Solve a t² + 2 b t + c = 0 with b = (o − c)·d; the half-b form keeps one cancellation out.
  const Vec3 oc = r.o - s.centre;
  const double a = dot(r.d, r.d);
  const double b = dot(oc, r.d);
  const double c = dot(oc, oc) - s.radius * s.radius;
  const double disc = b * b - a * c;
  if (disc < 0.0) return -1.0;
  const double sq = std::sqrt(disc);
  const double t_near = (-b - sq) / a;
  if (t_near > t_min && t_near < t_max) return t_near;
  const double t_far = (-b + sq) / a;
  if (t_far > t_min && t_far < t_max) return t_far;
  return -1.0;
}

inline double intersect_triangle(const Triangle& tri, const Ray& r, double t_min, double t_max) {
  const Vec3 p = cross(r.d, tri.e2);
  const double det = dot(tri.e1, p);
  // Parallel ray (or a degenerate triangle, which the scene reader rejects).
  if (det == 0.0) return -1.0;
  const double inv = 1.0 / det;
  const Vec3 s = r.o - tri.v0;
  const double b1 = dot(s, p) * inv;
  if (b1 < 0.0 || b1 > 1.0) return -1.0;
  const Vec3 q = cross(s, tri.e1);
  const double b2 = dot(r.d, q) * inv;
  if (b2 < 0.0 || b1 + b2 > 1.0) return -1.0;
  const double t = dot(tri.e2, q) * inv;
  return (t > t_min && t < t_max) ? t : -1.0;
}

inline double intersect_parallelogram(const Parallelogram& pg, const Ray& r, double t_min, double t_max) {
  const double denom = dot(pg.plane_n, r.d);
  if (denom == 0.0) return -1.0;  // parallel to the plane
  const double t = dot(pg.plane_n, pg.corner - r.o) / denom;
  if (!(t > t_min && t < t_max)) return -1.0;
  const Vec3 q = r.at(t) - pg.corner;
  const double a = dot(pg.w, cross(q, pg.v));
  const double b = dot(pg.w, cross(pg.u, q));
  if (a < 0.0 || a > 1.0 || b < 0.0 || b > 1.0) return -1.0;
  return t;
}

}  // namespace lumiflow::render
