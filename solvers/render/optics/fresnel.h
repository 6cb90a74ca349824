// Fresnel reflectance of a smooth dielectric interface, unpolarised light.
//
// Exact form (Hecht, "Optics", §4.6; pbrt-v4 §9.3 FrDielectric):
//   sin θt = (ηi/ηt) sin θi                           Snell's law
//   r_s = (ηi cos θi − ηt cos θt) / (ηi cos θi + ηt cos θt)
//   r_p = (ηt cos θi − ηi cos θt) / (ηt cos θi + ηi cos θt)
//   R = (r_s² + r_p²) / 2,  T = 1 − R;  R = 1 when sin θt ≥ 1 (total internal reflection)
// Schlick (1994): R ≈ R0 + (1 − R0)(1 − cos θ)^5 with R0 = ((ηi − ηt)/(ηi + ηt))², where
// θ is the angle on the optically thinner side (θt when leaving the denser medium).
#pragma once
#include <algorithm>
#include <cmath>

namespace lumiflow::render {

struct FresnelTerms {
  double rs2 = 1.0;  // s-polarised reflectance r_s²
  double rp2 = 1.0;  // p-polarised reflectance r_p²
  double cos_t = 0.0;
  bool total_internal_reflection = true;
  double reflectance() const { return 0.5 * (rs2 + rp2); }
};

// cos_i in [0, 1]: cosine of the incidence angle; eta_i, eta_t: indices on the incident and
// transmitted side.
inline FresnelTerms fresnel_dielectric_terms(double cos_i, double eta_i, double eta_t) {
  cos_i = std::clamp(cos_i, 0.0, 1.0);
  const double sin_i2 = std::max(0.0, 1.0 - cos_i * cos_i);
  const double ratio = eta_i / eta_t;
  const double sin_t2 = ratio * ratio * sin_i2;
  FresnelTerms f;
  if (sin_t2 >= 1.0) return f;  // total internal reflection
  const double cos_t = std::sqrt(1.0 - sin_t2);
  const double rs = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t);
  const double rp = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t);
  f.rs2 = rs * rs;
  f.rp2 = rp * rp;
  f.cos_t = cos_t;
  f.total_internal_reflection = false;
  return f;
}

inline double fresnel_dielectric(double cos_i, double eta_i, double eta_t) {
  return fresnel_dielectric_terms(cos_i, eta_i, eta_t).reflectance();
}

inline double fresnel_schlick(double cos_i, double eta_i, double eta_t) {
  const double r0 = (eta_i - eta_t) / (eta_i + eta_t);
  const double R0 = r0 * r0;
  double c = std::clamp(cos_i, 0.0, 1.0);
  if (eta_i > eta_t) {  // leaving the denser medium: use the transmitted angle
    const double ratio = eta_i / eta_t;
    const double sin_t2 = ratio * ratio * (1.0 - c * c);
    if (sin_t2 >= 1.0) return 1.0;
    c = std::sqrt(1.0 - sin_t2);
  }
  const double m = 1.0 - c;
  return R0 + (1.0 - R0) * m * m * m * m * m;
}

// Closed forms used as oracles.
inline double brewster_angle(double eta_i, double eta_t) { return std::atan(eta_t / eta_i); }
inline double critical_angle(double eta_i, double eta_t) { return std::asin(eta_t / eta_i); }  // eta_i > eta_t

}  // namespace lumiflow::render
