// Whitted ray tracing (Whitted 1980; the seed report §2):
//   I = I_a + k_d Σ_j (N·L_j) + k_s S + k_t T
// exact:  local terms over every point and directional light with a shadow ray each;
//         Phong/Blinn-Phong add k_s·S (mirror recursion), conductors reflect·S (no local),
//         dielectrics F·S + (1 − F)·tint·T with F the exact unpolarised Fresnel reflectance
//         (optics/fresnel.h), total internal reflection when Snell has no solution (then
//         F = 1), Beer–Lambert absorption exp(−σ_a t) on segments inside the medium.
// seed:   framework-facts §1.7 — first point light only; local + S (Phong) and
//         local + S + T (dielectric, IOR fixed at 1.5, T = 0 under TIR), unweighted; a
//         "decay" 0.8 per reflection / 0.7 per refraction used only to stop below 1e-5;
//         conductors are Lambertian (the seed picks the class by property presence).
// The ambient term I_a is NRenderer's constant ambient, 0.
#include <cmath>

#include "render/integrators/integrators.h"
#include "render/integrators/local_shading.h"
#include "render/optics/fresnel.h"

namespace lumiflow::render {
namespace {

struct Whitted {
  const Scene& scene;
  const WhittedParams& p;
  Rng& rng;
  RayCounts& counts;
  bool need_reflect, need_refract;

  // Σ over lights of the unshadowed local term at a hit (n: the normal used for shading).
  Vec3 local(const Material& m, const Vec3& p_hit, const Vec3& v, const Vec3& n, bool seed) {
    Vec3 c{0.0, 0.0, 0.0};
    const std::size_t n_point = seed ? std::min<std::size_t>(1, scene.point_lights.size()) : scene.point_lights.size();
    for (std::size_t j = 0; j < n_point; ++j) {
      const PointLight& L = scene.point_lights[j];
      const Vec3 to = L.position - p_hit;
      const double dist = length(to);
      const Vec3 l = to / dist;
      if (dot(l, n) < 0.0) continue;
      ++counts.shadow;
      if (scene.occluded({p_hit, l}, p.t_min, dist)) continue;
      c += local_shade(m, v, l, n, seed) * L.intensity;
    }
    if (!seed) {
      for (const DirectionalLight& L : scene.directional_lights) {
        const Vec3 l = -L.direction;
        if (dot(l, n) < 0.0) continue;
        ++counts.shadow;
        if (scene.occluded({p_hit, l}, p.t_min, kInfinity)) continue;
        c += local_shade(m, v, l, n, false) * L.irradiance;
      }
    }
    return c;
  }

  Vec3 trace(const Ray& ray, int depth, const Vec3& weight, double decay) {
    // Step 1: depth cap and roulette (the seed's stops at every call).
    if (depth > p.max_depth) return Vec3(0.0);
    const double rr = roulette_weight(p.roulette, depth, weight, rng);
    if (rr == 0.0) return Vec3(0.0);
    // Step 2: closest hit.
    if (depth == 0) ++counts.primary; else ++counts.secondary;
    SurfaceHit hit;
    if (!scene.intersect(ray, p.t_min, kInfinity, hit)) return Vec3(0.0);
    const Material& m = scene.materials[static_cast<std::size_t>(hit.material)];
    const bool front = dot(ray.d, hit.n) < 0.0;
    const Vec3 nf = front ? hit.n : -hit.n;
    Vec3 c = p.variant == WhittedVariant::Seed ? seed_shade(m, ray, hit, depth, decay)
                                               : exact_shade(m, ray, hit, nf, front, depth, weight);
    // Step 3: absorption along a segment inside a dielectric.
    if (m.kind == MaterialKind::Dielectric && !front && max_component(m.absorption) > 0.0)
      for (int k = 0; k < 3; ++k) c[k] *= std::exp(-m.absorption[k] * hit.t);
    return c * rr;
  }

  Vec3 exact_shade(const Material& m, const Ray& ray, const SurfaceHit& hit, const Vec3& nf, bool front, int depth,
                   const Vec3& weight) {
    auto recurse = [&](const Vec3& dir, const Vec3& w) {
      if (max_component(w) < p.min_weight) return Vec3(0.0);
      return trace({hit.p, dir}, depth + 1, w, 1.0);
    };
    switch (m.kind) {
      case MaterialKind::Lambertian: return m.emission + local(m, hit.p, -ray.d, nf, false);
      case MaterialKind::Phong:
      case MaterialKind::BlinnPhong: {
        Vec3 c = m.emission + local(m, hit.p, -ray.d, nf, false);
        if (need_reflect) c += m.specular * recurse(reflect(ray.d, nf), weight * m.specular);
        return c;
      }
      case MaterialKind::Conductor:
        return m.emission + (need_reflect ? m.reflect * recurse(reflect(ray.d, nf), weight * m.reflect) : Vec3(0.0));
      case MaterialKind::Dielectric: {
        const double eta_i = front ? 1.0 : m.ior, eta_t = front ? m.ior : 1.0;
        const double cos_i = -dot(ray.d, nf);
        const double F = fresnel_dielectric(cos_i, eta_i, eta_t);
        Vec3 c = m.emission;
        c += F * recurse(reflect(ray.d, nf), weight * F);
        if (F < 1.0) {
          if (auto t = refract(ray.d, nf, eta_i, eta_t)) {
            const Vec3 w = (1.0 - F) * m.tint;
            c += w * recurse(normalize(*t), weight * w);
          }
        }
        return c;
      }
    }
    return Vec3(0.0);
  }

  Vec3 seed_shade(const Material& m, const Ray& ray, const SurfaceHit& hit, int depth, double decay) {
    // The seed shades with the unflipped normal and picks the class by property presence.
    const bool mirror = m.kind == MaterialKind::Phong || m.kind == MaterialKind::BlinnPhong;
    const bool glass = m.kind == MaterialKind::Dielectric;
    Material local_m = m;
    if (!mirror) local_m.kind = MaterialKind::Lambertian;
    Vec3 c = m.emission + local(local_m, hit.p, -ray.d, hit.n, true);
    if ((mirror || glass) && need_reflect) {
      const double d = decay * 0.8;  // per reflection
      if (d >= 1e-5) c += trace({hit.p, reflect(ray.d, hit.n)}, depth + 1, Vec3(1.0), d);
    }
    if (glass && need_refract) {
      const double d = decay * 0.7;  // per refraction
      const bool front = dot(ray.d, hit.n) < 0.0;
      const Vec3 nf = front ? hit.n : -hit.n;
      const double eta_i = front ? 1.0 : 1.5, eta_t = front ? 1.5 : 1.0;  // IOR hard-coded (seed)
      if (d >= 1e-5)
        if (auto t = refract(ray.d, nf, eta_i, eta_t)) c += trace({hit.p, normalize(*t)}, depth + 1, Vec3(1.0), d);
    }
    return c;
  }
};

}  // namespace

Vec3 whitted_radiance(const Scene& scene, const Ray& ray, const WhittedParams& p, Rng& rng, RayCounts& counts) {
  // Skip what the scene does not need: no specular surface and no dielectric → no
  // reflection rays; no dielectric → no refraction rays.
  const SceneFeatures& f = scene.features();
  const bool all = !p.feature_skips;
  Whitted w{scene, p, rng, counts, all || f.specular || f.dielectric, all || f.dielectric};
  return w.trace(ray, 0, Vec3(1.0), 1.0);
}

}  // namespace lumiflow::render
