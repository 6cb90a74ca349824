// Sampling a Field at a world position: (bi/tri)linear, and the framework's tensor-product
// monotone cubic Hermite (docs/seed.md#fluid-mac-grid, CubicGridData::interpolate) with its
// period-2 response damped as linear interpolation damps it (monotone_cubic_1d).
//
// Out-of-range positions are clamped to the sample lattice (constant extrapolation), which
// is what the framework's index clamping does on the tangential axes.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "euler/grid/field.h"
#include "euler/grid/linear4.h"

namespace lumiflow::euler {

// MonotoneCubic: monotone_cubic_1d per axis; FrameworkCubic: the framework's unmodified
// framework_cubic_1d, which keeps the period-2 mode (kept to reproduce and measure it).
enum class Interpolation { Linear, MonotoneCubic, FrameworkCubic };
// The interpolations by name (the choices of scalar_interpolation; ParamReader::get_enum). The
// sampling kernels branch on the value once per stencil (advection.h, sample below).
inline const std::vector<std::pair<std::string, Interpolation>> kInterpolations = {
    {"monotone_cubic", Interpolation::MonotoneCubic},
    {"linear", Interpolation::Linear},
    {"framework_cubic", Interpolation::FrameworkCubic}};

// Continuous lattice coordinate of `x` along `axis`, clamped to [0, size-1]; returns the
// base index (≤ size-2 when size ≥ 2) and the fraction in [0, 1].
template <int Dim>
inline void lattice_coordinate(const Field<Dim>& f, const RVec<Dim>& x, double inv_h, int axis, int& base,
                               double& t) {
  const int n = f.size[axis];
  const double s0 = x[axis] * inv_h - f.offset[axis];
  const double top = static_cast<double>(n - 1);
  const double s = s0 > 0 ? (s0 < top ? s0 : top) : 0.0;  // NaN goes to 0: a blow-up is caught later, not a crash
  base = std::min(static_cast<int>(s), std::max(n - 2, 0));
  t = s - base;
}

// The 2^Dim lattice samples around x that linear interpolation uses: the lower corner's
// index, the index step along each axis (0 on an axis of one sample) and the fractions.
template <int Dim>
struct LinearStencil {
  std::ptrdiff_t base = 0;
  std::ptrdiff_t step[Dim];
  double t[Dim];
  LinearStencil() = default;
  LinearStencil(const Field<Dim>& f, const RVec<Dim>& x, double inv_h) {
    std::ptrdiff_t s = 1;
    for (int a = 0; a < Dim; ++a) {
      int b;
      lattice_coordinate(f, x, inv_h, a, b, t[a]);
      base += b * s;
      step[a] = f.size[a] > 1 ? s : 0;
      s *= f.size[a];
    }
  }
};

// Min and max of the 2^Dim samples around x (the stencil of linear interpolation), for the
// MacCormack and BFECC clamps.
template <int Dim>
inline void stencil_range(const Field<Dim>& f, const RVec<Dim>& x, double inv_h, double& lo, double& hi) {
  const LinearStencil<Dim> st(f, x, inv_h);
  lo = hi = f.data[static_cast<std::size_t>(st.base)];
  for (int corner = 1; corner < (1 << Dim); ++corner) {
    std::ptrdiff_t id = st.base;
    for (int a = 0; a < Dim; ++a)
      if (corner & (1 << a)) id += st.step[a];
    const double v = f.data[static_cast<std::size_t>(id)];
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
}

// Linear interpolation with the stencil's weights (the same stencil serves every field of
// the same layout: density and temperature share their departure points).
template <int Dim>
inline double interpolate(const LinearStencil<Dim>& st, const double* data) {
  const double* t = st.t;
  const std::ptrdiff_t* step = st.step;
  const double* d = data + st.base;
  if constexpr (Dim == 2) {
    const double a0 = d[0] + t[0] * (d[step[0]] - d[0]);
    const double a1 = d[step[1]] + t[0] * (d[step[1] + step[0]] - d[step[1]]);
    return a0 + t[1] * (a1 - a0);
  } else {
    static_assert(Dim == 3, "2D and 3D grids");
    const std::ptrdiff_t sx = step[0], sy = step[1], sz = step[2];
    auto lx = [&](const double* p) { return p[0] + t[0] * (p[sx] - p[0]); };
    const double a00 = lx(d), a10 = lx(d + sy), a01 = lx(d + sz), a11 = lx(d + sy + sz);
    const double b0 = a00 + t[1] * (a10 - a00), b1 = a01 + t[1] * (a11 - a01);
    return b0 + t[2] * (b1 - b0);
  }
}

template <int Dim>
inline double interpolate(const LinearStencil<Dim>& st, const Field<Dim>& f) {
  return interpolate(st, f.data.data());
}

template <int Dim>
inline double sample_linear(const Field<Dim>& f, const RVec<Dim>& x, double inv_h) {
  return interpolate(LinearStencil<Dim>(f, x, inv_h), f);
}

// sample_linear along a row of positions that differ only in their first coordinate (the
// samples of one grid row): the lattice coordinates of the other axes are computed once per
// row instead of once per sample, from sample_linear's stencil. An axis whose fraction is
// exactly 0 on this row (a staggered component sampled at another component's faces or at
// cell centres lies on its lattice along one or two axes) is left out of the interpolation:
// its lerp a + 0·(b − a) returns a, so the value is sample_linear's; only a zero result may
// differ in its sign (±0), which no caller can tell apart (x − Δt·(±0) = x).
template <int Dim>
class RowLinearSampler {
 public:
  RowLinearSampler() = default;
  RowLinearSampler(const Field<Dim>& f, const RVec<Dim>& x_row, double inv_h)
      : data_(f.data.data()), offset0_(f.offset[0]), top_(static_cast<double>(f.size[0] - 1)),
        last_base_(std::max(f.size[0] - 2, 0)) {
    RVec<Dim> x = x_row;
    x[0] = 0.0;
    proto_ = LinearStencil<Dim>(f, x, inv_h);
    int b0;
    double t0;
    lattice_coordinate(f, x, inv_h, 0, b0, t0);
    proto_.base -= b0;  // the other axes' part of the base index
    row_data_ = data_ + proto_.base;
    for (int a = 1; a < Dim; ++a)
      if (proto_.t[a] == 0.0) on_lattice_ |= 1u << a;
  }
  // The value at (x0, x_row[1], …).
  double at(double x0, double inv_h) const {
    const double s0 = x0 * inv_h - offset0_;
    const double s = s0 > 0 ? (s0 < top_ ? s0 : top_) : 0.0;  // as lattice_coordinate
    const int b = std::min(static_cast<int>(s), last_base_);
    const double t0 = s - b;
    const double* d = row_data_ + b;
    const std::ptrdiff_t sx = proto_.step[0];
    auto lx = [&](const double* p) { return p[0] + t0 * (p[sx] - p[0]); };  // as interpolate()
    if constexpr (Dim == 2) {
      if (on_lattice_ == 2u) return lx(d);
    } else {
      const std::ptrdiff_t sy = proto_.step[1], sz = proto_.step[2];
      switch (on_lattice_) {
        case 6u: return lx(d);
        case 4u: {  // z on the lattice
          const double a00 = lx(d), a10 = lx(d + sy);
          return a00 + proto_.t[1] * (a10 - a00);
        }
        case 2u: {  // y on the lattice
          const double a00 = lx(d), a01 = lx(d + sz);
          return a00 + proto_.t[2] * (a01 - a00);
        }
        default: break;
      }
    }
    LinearStencil<Dim> st = proto_;
    st.base += b;
    st.t[0] = t0;
    return interpolate(st, data_);
  }
  // at() at four positions x0[lane], lane by lane the same operations (linear4.h).
  Double4 at4(Double4 x0, double inv_h) const {
    Long4 b;
    Double4 t0;
    lattice_coordinate4(x0, inv_h, offset0_, top_, last_base_, b, t0);
    const double* d[4];
    for (int k = 0; k < 4; ++k) d[k] = row_data_ + b[k];
    const std::ptrdiff_t sx = proto_.step[0];
    if constexpr (Dim == 2) {
      if (on_lattice_ == 2u) return lerp_x4(d, 0, sx, t0);
    } else {
      switch (on_lattice_) {
        case 6u: return lerp_x4(d, 0, sx, t0);
        case 4u: {
          const Double4 a00 = lerp_x4(d, 0, sx, t0), a10 = lerp_x4(d, proto_.step[1], sx, t0);
          return a00 + splat4(proto_.t[1]) * (a10 - a00);
        }
        case 2u: {
          const Double4 a00 = lerp_x4(d, 0, sx, t0), a01 = lerp_x4(d, proto_.step[2], sx, t0);
          return a00 + splat4(proto_.t[2]) * (a01 - a00);
        }
        default: break;
      }
    }
    Double4 t[Dim];
    t[0] = t0;
    for (int a = 1; a < Dim; ++a) t[a] = splat4(proto_.t[a]);
    return lerp_corners4<Dim>(d, proto_.step, t);
  }

 private:
  // The field's values and x lattice, copied in: stores the caller makes between samples
  // could alias the Field object, and every sample would reload them from it.
  const double* data_ = nullptr;
  const double* row_data_ = nullptr;  // data_ + the other axes' part of the base index
  double offset0_ = 0.0, top_ = 0.0;
  int last_base_ = 0;
  LinearStencil<Dim> proto_;
  unsigned on_lattice_ = 0;  // bit a: the row's fraction on axis a is 0
};

// The framework's 1D monotone cubic Hermite on q1..q4 at fraction t between q2 and q3. The
// tangents (q3-q1)/2 and (q4-q2)/2 are clamped to the sign of Δq = q3-q2 (zero when Δq = 0), as
// the framework does. (The framework's `else if (deltaq < 0.0001)` quirk, which also treats
// small positive Δq as negative, is not copied.) monotone_cubic_1d below is this interpolant
// with its period-2 response made that of linear interpolation.
//
// The clamp is written branch-free, as a clamp of both tangents to [lo, hi] = [0, ∞) for
// Δq > 0, (−∞, 0] for Δq < 0 and [0, 0] otherwise (the same values as the branches): the signs
// in smoke are data-dependent, and branches here mispredicted on a large share of samples.
inline double framework_cubic_1d(double q1, double q2, double q3, double q4, double t) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double dq = q3 - q2;
  const double lo = dq < 0 ? -inf : 0.0, hi = dq > 0 ? inf : 0.0;
  const double d1 = std::min(std::max(0.5 * (q3 - q1), lo), hi);
  const double d2 = std::min(std::max(0.5 * (q4 - q2), lo), hi);
  const double a3 = d1 + d2 - 2.0 * dq;
  const double a2 = 3.0 * dq - 2.0 * d1 - d2;
  return ((a3 * t + a2) * t + d1) * t + q2;
}

// The monotone cubic used for density and temperature: framework_cubic_1d with the period-2
// (Nyquist) mode of the samples damped as linear interpolation damps it.
//
// Why: the centred tangents cannot see a period-2 input (q3 − q1 = 0 for it) and the clamp zeroes
// them at every node of a zig-zag, so the framework's cubic interpolates q_k = (−1)^k by the
// smoothstep 1 − 2(3t² − 2t³): a semi-Lagrangian step keeps 1 − 6t² + 4t³ of the mode where
// linear interpolation keeps 1 − 2t (0.94 against 0.8 at t = 0.1). In the smoke under the
// plate the surviving mode couples to the vertical velocity through the buoyancy (a
// grid-scale internal wave of the stratified layer) and shows as stripes two cells wide
// (solvers/euler/README.md#period-2-stripes). The changes, which leave resolved data alone:
//   - a zig-zag stencil (q2 and q3 both strict extrema of the four samples) holds only the
//     unresolved mode: it is interpolated linearly;
//   - otherwise the cubic is corrected by −2t(1 − t)(1 − 2t)·P, P = (q4 − q1 + 3(q2 − q3))/8
//     the stencil's period-2 amplitude (P = 1 for q_k = (−1)^k, a third difference: 0 on
//     quadratics), which gives the mode exactly the gain 1 − 2t of linear interpolation. On
//     smooth data P = O(h³): the interpolant stays third order and exact on quadratics (the
//     interpolation error of a sampled sine is half the framework's);
//   - where the framework's value lies within [min(q2, q3), max(q2, q3)] the corrected one is
//     clamped to that range, so flat intervals stay flat and monotone data stay in range.
// Branch-free (selects on computed values) for the four-lane copy in cubic4.h.
inline double monotone_cubic_1d(double q1, double q2, double q3, double q4, double t) {
  const double cubic = framework_cubic_1d(q1, q2, q3, q4, t);
  const double period2 = 0.125 * ((q4 - q1) + 3.0 * (q2 - q3));
  const double corrected = cubic - 2.0 * t * (1.0 - t) * (1.0 - 2.0 * t) * period2;
  const double lo = std::min(q2, q3), hi = std::max(q2, q3);
  const bool inside = cubic >= lo && cubic <= hi;
  const double kept = inside ? std::min(std::max(corrected, lo), hi) : corrected;
  const double e1 = q2 - q1, dq = q3 - q2, e3 = q4 - q3;
  const bool zigzag = (e1 > 0 && dq < 0 && e3 > 0) || (e1 < 0 && dq > 0 && e3 < 0);
  return zigzag ? q2 + t * dq : kept;
}

// The 4^Dim samples of the tensor-product cubic around x: per axis the four offsets
// base−1..base+2, clamped to the lattice (edge stencils clamped), and the fraction.
template <int Dim>
struct CubicStencil {
  std::ptrdiff_t off[Dim][4];
  double t[Dim];
  CubicStencil(const Field<Dim>& f, const RVec<Dim>& x, double inv_h) {
    std::ptrdiff_t s = 1;
    for (int a = 0; a < Dim; ++a) {
      int b;
      lattice_coordinate(f, x, inv_h, a, b, t[a]);
      for (int k = 0; k < 4; ++k) off[a][k] = std::clamp(b - 1 + k, 0, f.size[a] - 1) * s;
      s *= f.size[a];
    }
  }
};

using Cubic1d = double (*)(double, double, double, double, double);

// The tensor product of the 1D cubic `Cubic` (rows along x, then y, then z).
template <int Dim, Cubic1d Cubic = monotone_cubic_1d>
inline double interpolate(const CubicStencil<Dim>& st, const double* d) {
  const auto& off = st.off;
  auto row = [&](std::ptrdiff_t o) {
    return Cubic(d[o + off[0][0]], d[o + off[0][1]], d[o + off[0][2]], d[o + off[0][3]], st.t[0]);
  };
  if constexpr (Dim == 2) {
    double q[4];
    for (int k = 0; k < 4; ++k) q[k] = row(off[1][k]);
    return Cubic(q[0], q[1], q[2], q[3], st.t[1]);
  } else {
    double r[4];
    for (int m = 0; m < 4; ++m) {
      double q[4];
      for (int k = 0; k < 4; ++k) q[k] = row(off[1][k] + off[2][m]);
      r[m] = Cubic(q[0], q[1], q[2], q[3], st.t[1]);
    }
    return Cubic(r[0], r[1], r[2], r[3], st.t[2]);
  }
}

template <int Dim>
inline double interpolate(const CubicStencil<Dim>& st, const Field<Dim>& f) {
  return interpolate(st, f.data.data());
}

template <int Dim>
inline double sample_cubic(const Field<Dim>& f, const RVec<Dim>& x, double inv_h) {
  return interpolate(CubicStencil<Dim>(f, x, inv_h), f);
}

template <int Dim>
inline double sample_framework_cubic(const Field<Dim>& f, const RVec<Dim>& x, double inv_h) {
  return interpolate<Dim, framework_cubic_1d>(CubicStencil<Dim>(f, x, inv_h), f.data.data());
}

template <int Dim>
inline double sample(const Field<Dim>& f, const RVec<Dim>& x, double inv_h, Interpolation mode) {
  return mode == Interpolation::Linear          ? sample_linear(f, x, inv_h)
         : mode == Interpolation::FrameworkCubic ? sample_framework_cubic(f, x, inv_h)
                                                 : sample_cubic(f, x, inv_h);
}

}  // namespace lumiflow::euler
