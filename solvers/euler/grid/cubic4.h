// The tensor-product monotone cubic (interpolation.h) at four positions at once,
// in four double lanes, for the Euler back-trace of the smoke's density and temperature.
//
// As in linear4.h the arithmetic runs in the lanes; each stencil row of a lane (four
// consecutive samples away from the x edges) is one load, and four lanes' rows are transposed
// into one register per row position; at an x edge the samples are loaded one by one. Each lane performs the operations of CubicStencil and of the
// scalar interpolate() in the same order (rows along x, then y, then z), with the tangent clamp
// written as the comparisons std::max and std::min make and no fused multiply-add: the result
// is the scalar one bit for bit, signed zeros and infinities included. A NaN stays a NaN,
// though its payload (which operand's NaN survives) may differ; the smoke solver stops at any
// non-finite value.
#pragma once
#include <limits>

#include "euler/grid/linear4.h"

namespace lumiflow::euler {

// framework_cubic_1d lane by lane.
[[gnu::always_inline]] inline Double4 framework_cubic4(Double4 q1, Double4 q2, Double4 q3, Double4 q4, Double4 t) {
  const Double4 zero = splat4(0.0), inf = splat4(std::numeric_limits<double>::infinity());
  const Double4 dq = q3 - q2;
  const Double4 lo = dq < zero ? -inf : zero, hi = dq > zero ? inf : zero;
  // std::max(x, lo) is (x < lo ? lo : x); std::min(y, hi) is (hi < y ? hi : y).
  auto clamp = [&](Double4 x) {
    const Double4 y = x < lo ? lo : x;
    return hi < y ? hi : y;
  };
  const Double4 d1 = clamp(splat4(0.5) * (q3 - q1));
  const Double4 d2 = clamp(splat4(0.5) * (q4 - q2));
  const Double4 a3 = d1 + d2 - splat4(2.0) * dq;
  const Double4 a2 = splat4(3.0) * dq - splat4(2.0) * d1 - d2;
  return ((a3 * t + a2) * t + d1) * t + q2;
}

// monotone_cubic_1d lane by lane (the masks are the scalar code's bools; && and || on them
// are & and |, which evaluate both sides: the same values, as nothing there has side effects).
[[gnu::always_inline]] inline Double4 monotone_cubic4(Double4 q1, Double4 q2, Double4 q3, Double4 q4, Double4 t) {
  const Double4 zero = splat4(0.0), one = splat4(1.0), two = splat4(2.0);
  const Double4 cubic = framework_cubic4(q1, q2, q3, q4, t);
  const Double4 period2 = splat4(0.125) * ((q4 - q1) + splat4(3.0) * (q2 - q3));
  const Double4 corrected = cubic - two * t * (one - t) * (one - two * t) * period2;
  const Double4 lo = q3 < q2 ? q3 : q2, hi = q2 < q3 ? q3 : q2;  // std::min(q2, q3), std::max(q2, q3)
  const Long4 inside = (cubic >= lo) & (cubic <= hi);
  const Double4 low_clamped = corrected < lo ? lo : corrected;
  const Double4 kept = inside ? (hi < low_clamped ? hi : low_clamped) : corrected;
  const Double4 e1 = q2 - q1, dq = q3 - q2, e3 = q4 - q3;
  const Long4 zigzag = ((e1 > zero) & (dq < zero) & (e3 > zero)) | ((e1 < zero) & (dq > zero) & (e3 < zero));
  return zigzag ? q2 + t * dq : kept;
}

// out[j][k] = in[k][j]: four runs of four samples into one register per run position.
[[gnu::always_inline]] inline void transpose4(const Double4 (&in)[4], Double4 (&out)[4]) {
  const Double4 lo01 = __builtin_shuffle(in[0], in[1], Long4{0, 4, 2, 6});
  const Double4 hi01 = __builtin_shuffle(in[0], in[1], Long4{1, 5, 3, 7});
  const Double4 lo23 = __builtin_shuffle(in[2], in[3], Long4{0, 4, 2, 6});
  const Double4 hi23 = __builtin_shuffle(in[2], in[3], Long4{1, 5, 3, 7});
  out[0] = __builtin_shuffle(lo01, lo23, Long4{0, 1, 4, 5});
  out[1] = __builtin_shuffle(hi01, hi23, Long4{0, 1, 4, 5});
  out[2] = __builtin_shuffle(lo01, lo23, Long4{2, 3, 6, 7});
  out[3] = __builtin_shuffle(hi01, hi23, Long4{2, 3, 6, 7});
}

// CubicStencil at four positions: per axis the four clamped sample offsets and the fraction.
// x_runs: in every lane the x offsets are four consecutive samples (no clamp at an x edge), so
// each stencil row of a lane is one load of four values.
template <int Dim>
struct CubicStencil4 {
  Long4 off[Dim][4];
  Double4 t[Dim];
  bool x_runs = false;
  CubicStencil4(const Field<Dim>& f, const Double4 (&x)[Dim], double inv_h) {
    std::ptrdiff_t s = 1;
    for (int a = 0; a < Dim; ++a) {
      const int n = f.size[a];
      Long4 b;
      lattice_coordinate4(x[a], inv_h, f.offset[a], static_cast<double>(n - 1), n - 2 > 0 ? n - 2 : 0, b, t[a]);
      const Long4 zero = Long4{0, 0, 0, 0}, top = zero + (n - 1);
      for (int k = 0; k < 4; ++k) {
        const Long4 i = b + (k - 1);
        const Long4 clamped = i < zero ? zero : (top < i ? top : i);  // std::clamp(i, 0, n − 1)
        off[a][k] = clamped * s;
      }
      s *= n;
    }
    const Long4 span = off[0][3] - off[0][0];
    x_runs = span[0] == 3 && span[1] == 3 && span[2] == 3 && span[3] == 3;
  }
};

using Cubic1d4 = Double4 (*)(Double4, Double4, Double4, Double4, Double4);

// interpolate<Dim, Cubic>(CubicStencil, data) in every lane, with the lane copy of the 1D cubic
// (monotone_cubic4 for monotone_cubic_1d, framework_cubic4 for framework_cubic_1d).
template <int Dim, Cubic1d4 Cubic = monotone_cubic4>
[[gnu::always_inline]] inline Double4 interpolate4(const CubicStencil4<Dim>& st, const double* d) {
  // The x-cubic of the row whose other offsets sum to `o` (per lane).
  auto row = [&](const Long4& o) {
    Double4 q[4];
    const Long4 first = o + st.off[0][0];
    if (st.x_runs) {  // one load per lane, transposed: q[j][lane] = d[first[lane] + j]
      const Double4 runs[4] = {load4(d + first[0]), load4(d + first[1]), load4(d + first[2]), load4(d + first[3])};
      transpose4(runs, q);
    } else {
      for (int j = 0; j < 4; ++j) {
        const Long4 at = o + st.off[0][j];
        q[j] = Double4{d[at[0]], d[at[1]], d[at[2]], d[at[3]]};
      }
    }
    return Cubic(q[0], q[1], q[2], q[3], st.t[0]);
  };
  if constexpr (Dim == 2) {
    Double4 q[4];
    for (int k = 0; k < 4; ++k) q[k] = row(st.off[1][k]);
    return Cubic(q[0], q[1], q[2], q[3], st.t[1]);
  } else {
    Double4 r[4];
    for (int m = 0; m < 4; ++m) {
      Double4 q[4];
      for (int k = 0; k < 4; ++k) q[k] = row(st.off[1][k] + st.off[2][m]);
      r[m] = Cubic(q[0], q[1], q[2], q[3], st.t[1]);
    }
    return Cubic(r[0], r[1], r[2], r[3], st.t[2]);
  }
}

}  // namespace lumiflow::euler
