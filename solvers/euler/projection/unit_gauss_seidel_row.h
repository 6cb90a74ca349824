// One colour of a plain red–black Gauss–Seidel half sweep along one row of a unit-link
// level (the fine pressure system), four cells at a time in four double lanes (an AVX
// register where there is one; GCC's vector extensions lower it to SSE2 pairs elsewhere).
//
// The cells of one colour are every second cell of the row, so their x neighbours, their
// neighbours along the other axes, their right-hand sides and inverse diagonals are every
// second value of eight consecutive ones: two loads and one shuffle each. Each lane computes
//   x_c = D⁻¹_c (b_c + ((x_{c+1} + x_{c−1}) + (x_{c+s1} + x_{c−s1}) + (x_{c+s2} + x_{c−s2})))
// with the operations of PoissonLevel::UnitStencil in the same order and no fused
// multiply-add, so the result is the scalar sweep's bit for bit. Only the four updated cells
// are stored; the other lanes of the loads are read and dropped. (64³: 0.20 → 0.16 ms per
// half sweep.) The dropped lanes are cells of the colour being updated, which at the edge of a
// thread's rows or layers the other thread may be writing at that moment: a formal data race
// that ThreadSanitizer reports, on values that are never used (aligned 8-byte loads on x86).
#pragma once
#include <cstddef>
#include <cstring>

namespace lumiflow::euler {

namespace unit_gs_detail {

using Double4 = double __attribute__((vector_size(32)));
using Index4 = long long __attribute__((vector_size(32)));

// p[0], p[2], p[4], p[6].
[[gnu::always_inline]] inline Double4 every_second(const double* p) {
  Double4 lo, hi;
  std::memcpy(&lo, p, sizeof lo);
  std::memcpy(&hi, p + 4, sizeof hi);
  return __builtin_shuffle(lo, hi, Index4{0, 2, 4, 6});
}

}  // namespace unit_gs_detail

// x[c] = inv_diag[c]·(b[c] + neighbour sum) for c = first, first + 2, … < end; stride[a] is
// the index step of axis a. Reads up to index end + 1 (the row's ghost cell) of x, b and
// inv_diag.
template <int Dim>
inline void unit_gauss_seidel_row(double* x, const double* b, const double* inv_diag, std::ptrdiff_t first,
                                  std::ptrdiff_t end, const std::ptrdiff_t (&stride)[Dim]) {
  using namespace unit_gs_detail;
  std::ptrdiff_t c = first;
  for (; c + 6 < end; c += 8) {
    Double4 t = every_second(x + c + 1) + every_second(x + c - 1);
    for (int a = 1; a < Dim; ++a) t += every_second(x + c + stride[a]) + every_second(x + c - stride[a]);
    const Double4 v = every_second(inv_diag + c) * (every_second(b + c) + t);
    for (int k = 0; k < 4; ++k) x[c + 2 * k] = v[k];
  }
  for (; c < end; c += 2) {
    double t = x[c + 1] + x[c - 1];
    for (int a = 1; a < Dim; ++a) t += x[c + stride[a]] + x[c - stride[a]];
    x[c] = inv_diag[c] * (b[c] + t);
  }
}

}  // namespace lumiflow::euler
