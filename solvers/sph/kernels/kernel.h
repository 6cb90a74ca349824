// SPH smoothing kernels in 2D and 3D with exact normalisation, all with compact support h
// (the support radius; W = 0 for r >= h), selected at run time.
//
//   poly6       Müller et al. 2003, Eq. (20): W = σ (h² − r²)³            (seed Eqs. (18), (23))
//               σ2 = 4/(πh⁸), σ3 = 315/(64πh⁹); its gradient is seed Eqs. (21), (26)
//   spiky       Müller et al. 2003, Eq. (21): W = σ (h − r)³               (seed Eq. (24))
//               σ2 = 10/(πh⁵), σ3 = 15/(πh⁶)
//   viscosity   Müller et al. 2003, Eq. (22): ∇²W = K (h − r)              (seed Eqs. (22), (25))
//               K2 = 40/(πh⁵), K3 = 45/(πh⁶). 3D: W = K h³/6 (−r³/2h³ + r²/h² + h/2r − 1).
//               2D: the kernel whose Laplacian is K (h − r) with W(h) = W'(h) = 0 is
//               W = K (h r²/4 − r³/9 − 5h³/36 − (h³/6) ln(r/h)); ∫W dA = K π h⁵/40, so the
//               normalised constant is 40/(πh⁵), not the seed's 30/(πh⁵).
//   cubic       cubic B-spline (Monaghan 1992) in the support-h convention of the framework's
//               CubicSpline.cpp: σ2 = 40/(7πh²), σ3 = 8/(πh³), q = r/h
//   wendland    Wendland C2 (Wendland 1995; Dehnen & Aly 2012): W = σ (1−q)⁴(1+4q),
//               σ2 = 7/(πh²), σ3 = 21/(2πh³)
//
// Constant sets:
//   exact   the normalised constants above (∫W dV = 1).
//   laplacian_30  the seed report's constants: 2D viscosity Laplacian 30/(πh⁵) (Eq. in §三(三)6),
//           all others as above (the seed's poly6 4/(πh⁸), its 2D poly6 gradient (21) and
//           its 3D constants (23)–(26) are the exact ones).
//   3d_in_2d  the 3D constants used in 2D: the seed author's first attempt, which made the
//           particles "explode" (report §四); kept so that the blow-up can be reproduced.
#pragma once
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "core/vec.h"

namespace lumiflow::sph {

enum class KernelKind { Poly6, Spiky, Viscosity, CubicSpline, WendlandC2 };
enum class KernelConstants { Exact, Laplacian30, ThreeDInTwoD };

// The choices of the kernel parameters (density_kernel, pressure_kernel, viscosity_kernel) and
// of kernel_constants: the names read, listed in errors and printed, with their values.
inline const std::vector<std::pair<std::string, KernelKind>> kKernelKinds = {
    {"poly6", KernelKind::Poly6},         {"spiky", KernelKind::Spiky},          {"viscosity", KernelKind::Viscosity},
    {"cubic", KernelKind::CubicSpline}, {"wendland", KernelKind::WendlandC2}};
inline const std::vector<std::pair<std::string, KernelConstants>> kKernelConstantSets = {
    {"exact", KernelConstants::Exact}, {"laplacian_30", KernelConstants::Laplacian30}, {"3d_in_2d", KernelConstants::ThreeDInTwoD}};

inline const char* kernel_name(KernelKind k) {
  for (const auto& [name, kind] : kKernelKinds)
    if (kind == k) return name.c_str();
  return "?";
}

template <int Dim>
class Kernel {
  static_assert(Dim == 2 || Dim == 3, "SPH kernels are defined for 2D and 3D");

 public:
  Kernel() = default;
  Kernel(KernelKind kind, double h, KernelConstants constants = KernelConstants::Exact)
      : kind_(kind), h_(h), h2_(h * h) {
    constexpr double pi = std::numbers::pi;
    // The constant set decides which dimension's normalisation is used.
    const bool as3d = Dim == 3 || constants == KernelConstants::ThreeDInTwoD;
    switch (kind) {
      case KernelKind::Poly6: sigma_ = as3d ? 315.0 / (64.0 * pi * std::pow(h, 9)) : 4.0 / (pi * std::pow(h, 8)); break;
      case KernelKind::Spiky: sigma_ = as3d ? 15.0 / (pi * std::pow(h, 6)) : 10.0 / (pi * std::pow(h, 5)); break;
      case KernelKind::Viscosity:
        // sigma_ holds the Laplacian constant K.
        if (as3d) sigma_ = 45.0 / (pi * std::pow(h, 6));
        else sigma_ = (constants == KernelConstants::Laplacian30 ? 30.0 : 40.0) / (pi * std::pow(h, 5));
        break;
      case KernelKind::CubicSpline: sigma_ = as3d ? 8.0 / (pi * h * h * h) : 40.0 / (7.0 * pi * h * h); break;
      case KernelKind::WendlandC2: sigma_ = as3d ? 21.0 / (2.0 * pi * h * h * h) : 7.0 / (pi * h * h); break;
    }
  }

  KernelKind kind() const { return kind_; }
  double h() const { return h_; }
  double sigma() const { return sigma_; }

  // The evaluations are forced inline and compute q = r/h only in the kernels that use it:
  // they run once per neighbour pair, and the division is as dear as the rest of poly6 or
  // spiky (the results are the same either way).

  // W(r).
  [[gnu::always_inline]] double value(double r) const {
    if (r >= h_) return 0.0;
    switch (kind_) {
      case KernelKind::Poly6: { const double d = h2_ - r * r; return sigma_ * d * d * d; }
      case KernelKind::Spiky: { const double d = h_ - r; return sigma_ * d * d * d; }
      case KernelKind::Viscosity: {
        const double q = r / h_;
        if constexpr (Dim == 3) {
          return sigma_ * h_ * h_ * h_ / 6.0 * (-q * q * q / 2.0 + q * q + 1.0 / (2.0 * q) - 1.0);
        } else {
          const double h3 = h_ * h_ * h_;
          return sigma_ * (h_ * r * r / 4.0 - r * r * r / 9.0 - 5.0 * h3 / 36.0 - h3 / 6.0 * std::log(q));
        }
      }
      case KernelKind::CubicSpline: {
        const double q = r / h_;
        if (q <= 0.5) return sigma_ * (6.0 * (q * q * q - q * q) + 1.0);
        else { const double d = 1.0 - q; return sigma_ * 2.0 * d * d * d; }
      }
      case KernelKind::WendlandC2: { const double q = r / h_; const double d = 1.0 - q; return sigma_ * d * d * d * d * (1.0 + 4.0 * q); }
    }
    return 0.0;
  }

  // dW/dr.
  [[gnu::always_inline]] double derivative(double r) const {
    if (r >= h_) return 0.0;
    switch (kind_) {
      case KernelKind::Poly6: { const double d = h2_ - r * r; return -6.0 * sigma_ * r * d * d; }
      case KernelKind::Spiky: { const double d = h_ - r; return -3.0 * sigma_ * d * d; }
      case KernelKind::Viscosity:
        if constexpr (Dim == 3) {
          const double q = r / h_;
          return sigma_ * h_ * h_ / 6.0 * (-1.5 * q * q + 2.0 * q - 1.0 / (2.0 * q * q));
        } else {
          const double h3 = h_ * h_ * h_;
          return sigma_ * (h_ * r / 2.0 - r * r / 3.0 - h3 / (6.0 * r));
        }
      case KernelKind::CubicSpline: {
        const double q = r / h_;
        if (q <= 0.5) return sigma_ / h_ * (18.0 * q * q - 12.0 * q);
        else { const double d = 1.0 - q; return -6.0 * sigma_ / h_ * d * d; }
      }
      case KernelKind::WendlandC2: { const double q = r / h_; const double d = 1.0 - q; return -20.0 * sigma_ / h_ * q * d * d * d; }
    }
    return 0.0;
  }

  // ∇W(r⃗) = r⃗/r dW/dr; zero at r = 0 (every kernel here is symmetric).
  [[gnu::always_inline]] Vec<Dim> gradient(const Vec<Dim>& rij, double r) const {
    if (r <= 0.0 || r >= h_) return Vec<Dim>{};
    return rij * (derivative(r) / r);
  }

  // ∇²W(r) = W'' + (d − 1) W'/r, closed forms; r > 0 (the self pair is never needed).
  [[gnu::always_inline]] double laplacian(double r) const {
    if (r >= h_) return 0.0;
    constexpr double dm1 = Dim - 1;
    switch (kind_) {
      case KernelKind::Poly6: {
        const double d = h2_ - r * r;
        return -6.0 * sigma_ * d * (Dim * h2_ - (Dim + 4) * r * r);
      }
      case KernelKind::Spiky: {
        const double d = h_ - r;
        return 6.0 * sigma_ * d - dm1 * 3.0 * sigma_ * d * d / r;
      }
      case KernelKind::Viscosity: return sigma_ * (h_ - r);
      case KernelKind::CubicSpline: {
        const double q = r / h_;
        if (q <= 0.5) return sigma_ / (h_ * h_) * ((36.0 * q - 12.0) + dm1 * (18.0 * q - 12.0));
        else { const double d = 1.0 - q; return sigma_ / (h_ * h_) * (12.0 * d - dm1 * 6.0 * d * d / q); }
      }
      case KernelKind::WendlandC2: {
        const double q = r / h_;
        const double d = 1.0 - q;
        return -20.0 * sigma_ / (h_ * h_) * d * d * ((1.0 - 4.0 * q) + dm1 * d);
      }
    }
    return 0.0;
  }

 private:
  KernelKind kind_ = KernelKind::Poly6;
  double h_ = 1.0, h2_ = 1.0;
  double sigma_ = 0.0;
};

}  // namespace lumiflow::sph
