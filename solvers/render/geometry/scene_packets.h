// Closest hits of a packet of rays in a prepared Scene (wide_packet.h), the answers of
// Scene::intersect for each ray, bit for bit: t, point, normal, primitive and material.
//
// The leaf tests are the single-ray ones (the four-lane triangle test for a mesh, the shape's
// own test otherwise), each against the ray's t_max one ulp up, so that every primitive at the
// closest t is seen. Scene::intersect breaks a tie at exactly the same t by the primitives'
// order in the scene, which is not kept after prepare(); a ray whose closest t is shared by
// two primitives is therefore traced again alone, by Scene::intersect itself. So is every ray
// of a scene without a BVH.
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>

#include "render/geometry/triangle_lanes.h"
#include "render/geometry/wide_packet.h"
#include "render/scene/scene.h"

namespace lumiflow::render {

template <int N = kPacketRays>
class ScenePackets {
 public:
  // The scene must outlive this object and stay prepared as it is. For a mesh (a BVH over
  // triangles only), the triangles are copied into the four-lane layout.
  explicit ScenePackets(const Scene& scene)
      : scene_(scene), mesh_(scene.uses_bvh() && scene.triangles.size() == scene.primitives.size()) {
    if (mesh_) lanes_.assign(scene.triangles);
  }

  // found[i] and hits[i] for rays[0, n), n ≤ N, each in (t_min, t_max) as Scene::intersect.
  template <class Count = NoTraversalCount>
  void intersect(const Ray* rays, int n, double t_min, double t_max, SurfaceHit* hits, bool* found,
                 Count count = {}) const {
    if (!scene_.uses_bvh()) {
      for (int r = 0; r < n; ++r) found[r] = scene_.intersect(rays[r], t_min, t_max, hits[r]);
      return;
    }
    double tm[N];
    int best[N];
    bool tie[N];
    for (int r = 0; r < N; ++r) {
      tm[r] = t_max;
      best[r] = -1;
      tie[r] = false;
    }
    // The closest-hit rule of Scene::closest_primitive, with a tie noted instead of decided.
    auto consider = [&](int r, int prim, double t) {
      if (!(t > t_min)) return;
      if (t < tm[r]) {
        tm[r] = t;
        best[r] = prim;
        tie[r] = false;
      } else if (t == tm[r] && best[r] >= 0) {
        tie[r] = true;
      }
    };
    if (mesh_) {
      closest_packet<N>(scene_.bvh(), rays, n, t_min, tm, [&](int first, int k, unsigned active, double*) {
        for (unsigned m = active; m != 0; m &= m - 1) {
          const int r = __builtin_ctz(m);
          for (int prim = first; prim < first + k; prim += 4) {
            double t[4];
            intersect_triangles<Double4>(lanes_, prim, rays[r], t_min, next_up(tm[r]), t);
            const int lanes = std::min(4, first + k - prim);
            for (int l = 0; l < lanes; ++l) consider(r, prim + l, t[l]);
          }
        }
      }, count);
    } else {
      closest_packet<N>(scene_.bvh(), rays, n, t_min, tm, [&](int first, int k, unsigned active, double*) {
        for (unsigned m = active; m != 0; m &= m - 1) {
          const int r = __builtin_ctz(m);
          for (int prim = first; prim < first + k; ++prim)
            consider(r, prim, scene_.primitive_t(prim, rays[r], t_min, next_up(tm[r])));
        }
      }, count);
    }
    for (int r = 0; r < n; ++r) {
      if (tie[r]) {
        found[r] = scene_.intersect(rays[r], t_min, t_max, hits[r]);
        continue;
      }
      found[r] = best[r] >= 0;
      if (found[r]) fill(best[r], rays[r], tm[r], hits[r]);
    }
  }

  // Whether the leaves take the mesh path (four triangles per test).
  bool mesh() const { return mesh_; }

 private:
  static double next_up(double t) {
    return t >= 0.0 && t < kInfinity ? std::bit_cast<double>(std::bit_cast<std::uint64_t>(t) + 1u) : t;
  }
  // The hit record of Scene::intersect (Scene::fill_hit).
  void fill(int prim, const Ray& r, double t, SurfaceHit& hit) const {
    const Primitive& p = scene_.primitives[static_cast<std::size_t>(prim)];
    hit.t = t;
    hit.p = r.at(t);
    hit.primitive = prim;
    hit.material = p.material;
    const auto k = static_cast<std::size_t>(p.index);
    switch (p.kind) {
      case ShapeKind::Sphere: hit.n = (hit.p - scene_.spheres[k].centre) / scene_.spheres[k].radius; break;
      case ShapeKind::Triangle: hit.n = scene_.triangles[k].normal; break;
      case ShapeKind::Parallelogram: hit.n = scene_.parallelograms[k].normal; break;
    }
  }

  const Scene& scene_;
  bool mesh_;
  TriangleSoA lanes_;
};

}  // namespace lumiflow::render
