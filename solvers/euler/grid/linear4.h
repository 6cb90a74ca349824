// Linear interpolation at four positions at once, in four double lanes (an AVX register where
// there is one; GCC's vector extensions lower it to SSE2 pairs elsewhere), for the Euler
// back-trace of semi-Lagrangian advection, which samples four consecutive faces of a row.
//
// The arithmetic (lattice coordinates, clamps, fractions, lerps) runs in the lanes; the
// samples themselves are loaded one by one into the lanes (gathers are slower than scalar
// loads on the development machine). Each lane performs the operations of LinearStencil and
// interpolate() in interpolation.h in the same order, with the comparisons the scalar
// clamps make (x > 0 ? (x < top ? x : top) : 0 sends NaN to 0 in both) and no fused
// multiply-add, so every lane gives the scalar result bit for bit.
#pragma once
#include <cstddef>
#include <cstring>

#include "euler/grid/field.h"

namespace lumiflow::euler {

using Double4 = double __attribute__((vector_size(32)));
using Long4 = long long __attribute__((vector_size(32)));

[[gnu::always_inline]] inline Double4 splat4(double x) { return Double4{x, x, x, x}; }

[[gnu::always_inline]] inline Double4 load4(const double* p) {
  Double4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store4(double* p, Double4 v) { std::memcpy(p, &v, sizeof v); }

// lattice_coordinate() in four lanes: the base index (≤ last, the largest base) and fraction.
[[gnu::always_inline]] inline void lattice_coordinate4(Double4 x, double inv_h, double offset, double top,
                                                       long long last, Long4& base, Double4& t) {
  const Double4 zero = splat4(0.0), top4 = splat4(top);
  const Double4 s0 = x * splat4(inv_h) - splat4(offset);
  const Double4 s = s0 > zero ? (s0 < top4 ? s0 : top4) : zero;
  const Long4 b = __builtin_convertvector(s, Long4);  // truncation, as static_cast<int>
  const Long4 last4 = Long4{last, last, last, last};
  base = b < last4 ? b : last4;  // std::min(b, last)
  t = s - __builtin_convertvector(base, Double4);
}

// The values p[lane][offset] of the four lanes' base pointers, one load per lane.
[[gnu::always_inline]] inline Double4 gather4(const double* const p[4], std::ptrdiff_t offset) {
  return Double4{p[0][offset], p[1][offset], p[2][offset], p[3][offset]};
}

// p + t0 (p[sx] − p) per lane, as interpolate()'s lx.
[[gnu::always_inline]] inline Double4 lerp_x4(const double* const p[4], std::ptrdiff_t at, std::ptrdiff_t sx,
                                              Double4 t0) {
  const Double4 v0 = gather4(p, at);
  return v0 + t0 * (gather4(p, at + sx) - v0);
}

// interpolate(LinearStencil, data) per lane: p[lane] is the lane's lower corner, step the
// index steps and t the fractions (shared by the lanes on axes ≥ 1 where the caller splats).
template <int Dim>
[[gnu::always_inline]] inline Double4 lerp_corners4(const double* const p[4], const std::ptrdiff_t (&step)[Dim],
                                                    const Double4 (&t)[Dim]) {
  if constexpr (Dim == 2) {
    const Double4 a0 = lerp_x4(p, 0, step[0], t[0]);
    const Double4 a1 = lerp_x4(p, step[1], step[0], t[0]);
    return a0 + t[1] * (a1 - a0);
  } else {
    static_assert(Dim == 3, "2D and 3D grids");
    const std::ptrdiff_t sx = step[0], sy = step[1], sz = step[2];
    const Double4 a00 = lerp_x4(p, 0, sx, t[0]), a10 = lerp_x4(p, sy, sx, t[0]);
    const Double4 a01 = lerp_x4(p, sz, sx, t[0]), a11 = lerp_x4(p, sy + sz, sx, t[0]);
    const Double4 b0 = a00 + t[1] * (a10 - a00), b1 = a01 + t[1] * (a11 - a01);
    return b0 + t[2] * (b1 - b0);
  }
}

// sample_linear(f, x, inv_h) at the four positions (x[0][lane], x[1][lane], …).
template <int Dim>
[[gnu::always_inline]] inline Double4 sample_linear4(const Field<Dim>& f, const double* data, const Double4 (&x)[Dim],
                                                     double inv_h) {
  Long4 index = Long4{0, 0, 0, 0};
  Double4 t[Dim];
  std::ptrdiff_t step[Dim];
  std::ptrdiff_t s = 1;
  for (int a = 0; a < Dim; ++a) {
    const int n = f.size[a];
    Long4 b;
    lattice_coordinate4(x[a], inv_h, f.offset[a], static_cast<double>(n - 1), n - 2 > 0 ? n - 2 : 0, b, t[a]);
    index += b * s;
    step[a] = n > 1 ? s : 0;
    s *= n;
  }
  const double* p[4];
  for (int k = 0; k < 4; ++k) p[k] = data + index[k];
  return lerp_corners4<Dim>(p, step, t);
}

}  // namespace lumiflow::euler
