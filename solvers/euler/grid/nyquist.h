// The share of a field's energy in the period-2 mode along x (the grid's Nyquist wavenumber,
// k = π/h), over a box of samples: the measure of grid-scale stripes.
//
// Each line of the box along x (fixed other indices, m samples) is weighted by the Hann window
// w_i = sin²(π (i + ½)/m), so that a smooth field that does not vanish at the box's ends
// leaks almost nothing into the Nyquist coefficient (unwindowed, a linear ramp would score
// 3/(4m²), as much as a visible stripe). The windowed Nyquist coefficient is
// N = Σ_i w_i (−1)^i f_i, and the fraction is
//
//   nyquist_fraction = Σ_lines N² / (W Σ_lines Σ_i w_i f_i²),   W = Σ_i w_i,
//
// in [0, 1] by Cauchy–Schwarz ((Σ w (−1)^i f)² ≤ Σ w · Σ w f²): 1 for a pure period-2 field
// f_i = c_line (−1)^i, exactly 0 for a constant one (m even), and far below 1e-6 for a smooth
// one. The total includes the mean: a stripe of amplitude a on a plume of density ρ scores
// about a²/ρ². An all-zero box scores 0.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "euler/grid/field.h"

namespace lumiflow::euler {

template <int Dim>
struct NyquistEnergy {
  double nyquist = 0.0;  // Σ_lines N²/W
  double total = 0.0;    // Σ_lines Σ_i w_i f_i²
  double fraction() const { return total > 0 ? nyquist / total : 0.0; }
};

// Over the samples [lo, hi) of f (clipped to the field), lines along axis 0.
template <int Dim>
NyquistEnergy<Dim> nyquist_energy_x(const Field<Dim>& f, IVec<Dim> lo, IVec<Dim> hi) {
  NyquistEnergy<Dim> e;
  for (int a = 0; a < Dim; ++a) {
    lo[a] = std::max(lo[a], 0);
    hi[a] = std::min(hi[a], f.size[a]);
    if (hi[a] <= lo[a]) return e;
  }
  const int m = hi[0] - lo[0];
  std::vector<double> w(static_cast<std::size_t>(m));
  double W = 0.0;
  for (int i = 0; i < m; ++i) {
    const double s = std::sin(std::numbers::pi * (i + 0.5) / m);
    w[static_cast<std::size_t>(i)] = s * s;
    W += s * s;
  }
  std::ptrdiff_t lines = 1;
  for (int a = 1; a < Dim; ++a) lines *= hi[a] - lo[a];
  for (std::ptrdiff_t l = 0; l < lines; ++l) {
    IVec<Dim> c = lo;
    std::ptrdiff_t rest = l;
    for (int a = 1; a < Dim; ++a) {
      c[a] = lo[a] + static_cast<int>(rest % (hi[a] - lo[a]));
      rest /= hi[a] - lo[a];
    }
    const double* row = f.data.data() + f.index(c);
    double n = 0.0, sum2 = 0.0;
    for (int i = 0; i < m; ++i) {
      const double wf = w[static_cast<std::size_t>(i)] * row[i];
      n += i % 2 == 0 ? wf : -wf;
      sum2 += wf * row[i];
    }
    e.nyquist += n * n / W;
    e.total += sum2;
  }
  return e;
}

template <int Dim>
double nyquist_fraction_x(const Field<Dim>& f, const IVec<Dim>& lo, const IVec<Dim>& hi) {
  return nyquist_energy_x(f, lo, hi).fraction();
}

}  // namespace lumiflow::euler
