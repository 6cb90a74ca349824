// Tait's equation of state (Tait 1888; Monaghan 1994; Becker & Teschner 2007), seed Eq. (19):
//   p = B ((ρ/ρ0)^γ − 1)
// with B either the seed's `stiffness` directly or B = ρ0 c0²/γ from a speed of sound c0
// (so that c0² = dp/dρ at ρ0). Negative pressures (ρ < ρ0, e.g. at a free surface) are
// clamped to 0 as in the seed, or kept (tensile, which attracts particles).
#pragma once
#include <cmath>

namespace lumiflow::sph {

struct TaitEos {
  double rho0 = 1000.0;        // rest density, kg/m^Dim
  double gamma = 7.0;          // exponent
  double B = 70.0;             // pressure scale, Pa
  bool clamp_negative = true;  // seed: p < 0 → 0

  static double b_from_sound_speed(double rho0, double c0, double gamma) { return rho0 * c0 * c0 / gamma; }
  // The speed of sound this B implies, c0 = sqrt(γB/ρ0).
  double sound_speed() const { return std::sqrt(gamma * B / rho0); }

  double pressure(double rho) const {
    const double ratio = rho / rho0;
    // γ = 7 is the common case: three multiplications instead of pow.
    double pw;
    if (gamma == 7.0) {
      const double r2 = ratio * ratio, r3 = r2 * ratio;
      pw = r3 * r3 * ratio;
    } else {
      pw = std::pow(ratio, gamma);
    }
    const double p = B * (pw - 1.0);
    return clamp_negative && p < 0.0 ? 0.0 : p;
  }
};

}  // namespace lumiflow::sph
