// The pressure Poisson system A p = b of the projection (seed eq. (9)-(14)), in the
// 5-point (2D) / 7-point (3D) form with solid neighbours dropped from the stencil:
//
//   (A p)_c = diag_c p_c − Σ_{fluid neighbours n} w_cn p_n,    diag_c = Σ_n w_cn
//
// On the fine grid w_cn = 1 between two fluid cells and 0 otherwise, so diag_c is the
// "number of valid neighbours" of eq. (14) and A = −h²∇²_h (symmetric positive
// semi-definite; constants per connected fluid region span its null space).
//
// Storage is *padded*: one ghost layer on every side holds zeros, so that stencil loops are
// branch-free. A link coefficient cp[a][c] couples cell c and c + stride[a]. Vectors of a
// level are padded too, and are 0 on every cell without an equation (ghosts, solids,
// isolated fluid cells): every operation here keeps that invariant. Coarse multigrid levels
// reuse the same struct with fractional link weights.
//
// Unit links (the fine level): every weight is 0 or 1, and a weight is 0 exactly where the
// neighbour has no equation, whose vector entry is 0 by the invariant. The neighbour sum is
// then the plain sum of the neighbours' values, the same terms in the same order, so the
// same bits, without reading the 3 weight arrays: the fine-level sweeps move less than half
// the memory (they are bandwidth-bound).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/parallel.h"
#include "euler/grid/field.h"
#include "euler/grid/loops.h"
#include "euler/projection/unit_gauss_seidel_row.h"

namespace lumiflow::euler {

template <int Dim>
struct PoissonLevel {
  IVec<Dim> n{};                          // interior cells per axis
  IVec<Dim> np{};                         // padded size, n + 2
  std::array<std::ptrdiff_t, Dim> stride{};
  std::ptrdiff_t size = 0;                // padded cell count
  std::vector<double> diag, inv_diag;     // 0 on ghosts and on cells without equation
  std::array<std::vector<double>, Dim> cp;
  std::vector<std::ptrdiff_t> row_base;   // padded index of (0, j, k) for each interior row
  std::vector<std::uint8_t> row_parity;   // (j + k) mod 2
  std::vector<int> component;             // connected fluid region, -1 elsewhere
  int components = 0;
  std::vector<std::ptrdiff_t> component_size;  // cells of each region
  std::ptrdiff_t unknowns = 0;            // cells with an equation
  bool unit_links = false;                // weights 0/1 as on the fine level (see above)
  std::vector<std::uint8_t> link_count;   // unit links: diag as a byte (filled by finalize)
  std::vector<std::uint8_t> active;       // 1 where the cell has an equation (diag > 0)

  void allocate(const IVec<Dim>& cells) {
    n = cells;
    std::ptrdiff_t s = 1;
    for (int a = 0; a < Dim; ++a) {
      np[a] = n[a] + 2;
      stride[a] = s;
      s *= np[a];
    }
    size = s;
    diag.assign(static_cast<std::size_t>(size), 0.0);
    inv_diag.assign(static_cast<std::size_t>(size), 0.0);
    link_count.assign(static_cast<std::size_t>(size), 0);
    active.assign(static_cast<std::size_t>(size), 0);
    for (int a = 0; a < Dim; ++a) cp[a].assign(static_cast<std::size_t>(size), 0.0);
    const std::ptrdiff_t rows = volume<Dim>(n) / n[0];
    row_base.resize(static_cast<std::size_t>(rows));
    row_parity.resize(static_cast<std::size_t>(rows));
    for (std::ptrdiff_t r = 0; r < rows; ++r) {
      std::ptrdiff_t rest = r, base = 1, parity = 0;
      for (int a = 1; a < Dim; ++a) {
        const std::ptrdiff_t c = rest % n[a];
        rest /= n[a];
        base += (c + 1) * stride[a];
        parity += c;
      }
      row_base[static_cast<std::size_t>(r)] = base;
      row_parity[static_cast<std::size_t>(r)] = static_cast<std::uint8_t>(parity & 1);
    }
  }
  std::ptrdiff_t rows() const { return static_cast<std::ptrdiff_t>(row_base.size()); }
  // Padded index of interior cell c.
  std::ptrdiff_t padded(const IVec<Dim>& c) const {
    std::ptrdiff_t id = 0;
    for (int a = 0; a < Dim; ++a) id += (c[a] + 1) * stride[a];
    return id;
  }
  std::vector<double> vector() const { return std::vector<double>(static_cast<std::size_t>(size), 0.0); }

  // diag from the links; cells without a link get no equation (inv_diag 0, vector value 0).
  void finalize() {
    unknowns = 0;
    for (std::ptrdiff_t r = 0; r < rows(); ++r) {
      const std::ptrdiff_t b = row_base[static_cast<std::size_t>(r)];
      for (std::ptrdiff_t c = b; c < b + n[0]; ++c) {
        double d = 0.0;
        for (int a = 0; a < Dim; ++a) d += cp[a][c] + cp[a][c - stride[a]];
        diag[c] = d;
        inv_diag[c] = d > 0 ? 1.0 / d : 0.0;
        link_count[c] = static_cast<std::uint8_t>(d);  // exact for unit links (d ≤ 2·Dim)
        active[c] = d > 0;
        if (d > 0) ++unknowns;
      }
    }
    label_components();
  }

  // Connected regions of cells with an equation (flood fill over the links).
  void label_components() {
    component.assign(static_cast<std::size_t>(size), -1);
    components = 0;
    std::vector<std::ptrdiff_t> stack;
    for (std::ptrdiff_t r = 0; r < rows(); ++r) {
      const std::ptrdiff_t b = row_base[static_cast<std::size_t>(r)];
      for (std::ptrdiff_t c0 = b; c0 < b + n[0]; ++c0) {
        if (diag[c0] <= 0 || component[c0] >= 0) continue;
        const int label = components++;
        component[c0] = label;
        stack.push_back(c0);
        while (!stack.empty()) {
          const std::ptrdiff_t c = stack.back();
          stack.pop_back();
          for (int a = 0; a < Dim; ++a) {
            const std::ptrdiff_t up = c + stride[a], dn = c - stride[a];
            if (cp[a][c] > 0 && component[up] < 0) { component[up] = label; stack.push_back(up); }
            if (cp[a][dn] > 0 && component[dn] < 0) { component[dn] = label; stack.push_back(dn); }
          }
        }
      }
    }
    component_size.assign(static_cast<std::size_t>(components), 0);
    for (int k : component)
      if (k >= 0) ++component_size[static_cast<std::size_t>(k)];
  }

  // The stencil with its arrays hoisted into locals (the hot loops use this): the
  // diagonal, its inverse and the neighbour sum at cell c.
  struct Stencil {
    const double* w[Dim];
    std::ptrdiff_t s[Dim];
    const double *d, *id;
    explicit Stencil(const PoissonLevel& L) : d(L.diag.data()), id(L.inv_diag.data()) {
      for (int a = 0; a < Dim; ++a) {
        w[a] = L.cp[a].data();
        s[a] = L.stride[a];
      }
    }
    double diag(std::ptrdiff_t c) const { return d[c]; }
    double inv_diag(std::ptrdiff_t c) const { return id[c]; }
    double sum(const double* x, std::ptrdiff_t c) const {
      double t = w[0][c] * x[c + 1] + w[0][c - 1] * x[c - 1];
      for (int a = 1; a < Dim; ++a) t += w[a][c] * x[c + s[a]] + w[a][c - s[a]] * x[c - s[a]];
      return t;
    }
  };

  // The unit-link stencil: the same sum without weights, and the inverse diagonal (1/k for
  // k ≤ 2·Dim links) from one byte per cell through a table holding exactly the values
  // finalize() computed, for the scalar sweeps (over-relaxed, and the first from x = 0): they
  // read x, b and a byte per cell instead of x, b and a double. The plain half sweep runs four
  // cells at a time (unit_gauss_seidel_row.h) and reads inv_diag, the same values. The
  // diagonal comes from its array: the loops that use it (A x, residuals) vectorise, and a
  // table lookup would make them gather.
  struct UnitStencil {
    std::ptrdiff_t s[Dim];
    const std::uint8_t* k;
    const double* d;
    double id_of[2 * Dim + 1];
    explicit UnitStencil(const PoissonLevel& L) : k(L.link_count.data()), d(L.diag.data()) {
      for (int a = 0; a < Dim; ++a) s[a] = L.stride[a];
      for (int j = 0; j <= 2 * Dim; ++j) id_of[j] = j > 0 ? 1.0 / static_cast<double>(j) : 0.0;
    }
    double diag(std::ptrdiff_t c) const { return d[c]; }
    double inv_diag(std::ptrdiff_t c) const { return id_of[k[c]]; }
    double sum(const double* x, std::ptrdiff_t c) const {
      double t = x[c + 1] + x[c - 1];
      for (int a = 1; a < Dim; ++a) t += x[c + s[a]] + x[c - s[a]];
      return t;
    }
  };
  // f(stencil) with the cheapest stencil this level allows.
  template <class F>
  void with_stencil(F&& f) const {
    if (unit_links) f(UnitStencil(*this));
    else f(Stencil(*this));
  }

  template <class F>
  void for_rows(F&& f) const {
    maybe_parallel_for(rows(), size, [&](std::ptrdiff_t r) { f(r, row_base[static_cast<std::size_t>(r)]); });
  }

  // y = A x
  void apply(const std::vector<double>& x, std::vector<double>& y) const {
    const double* xp = x.data();
    double* yp = y.data();
    with_stencil([&](const auto& st) {
      for_rows([&](std::ptrdiff_t, std::ptrdiff_t b) {
        for (std::ptrdiff_t c = b; c < b + n[0]; ++c) {
          // The sum is formed on every cell (it reads only padded storage) and the select
          // comes after it: loads under the condition would keep the loop from vectorising
          // (A x at 64³: 0.47 → 0.17 ms).
          const double d = st.diag(c), s = st.sum(xp, c);
          yp[c] = d > 0 ? d * xp[c] - s : 0.0;
        }
      });
    });
  }
  // r = b − A x
  void residual(const std::vector<double>& b, const std::vector<double>& x, std::vector<double>& r) const {
    const double* xp = x.data();
    const double* bp = b.data();
    double* rp = r.data();
    with_stencil([&](const auto& st) {
      for_rows([&](std::ptrdiff_t, std::ptrdiff_t base) {
        for (std::ptrdiff_t c = base; c < base + n[0]; ++c) {
          const double d = st.diag(c), r = bp[c] - (d * xp[c] - st.sum(xp, c));  // unconditional, as in apply()
          rp[c] = d > 0 ? r : 0.0;
        }
      });
    });
  }
  // Rows of one layer: the rows with the same coordinate on the last axis (a plane in 3D, a
  // row in 2D). Rows are numbered with axis 1 fastest, so layer L holds rows
  // [L·rows_per_layer(), (L + 1)·rows_per_layer()).
  std::ptrdiff_t layers() const { return n[Dim - 1]; }
  std::ptrdiff_t rows_per_layer() const { return rows() / n[Dim - 1]; }

  // One (over-)relaxed Gauss–Seidel half sweep on the cells of one colour ((i+j+k) mod 2).
  void gauss_seidel_colour(const std::vector<double>& b, std::vector<double>& x, int colour, double omega) const {
    with_stencil([&](const auto& st) {
      for_rows([&](std::ptrdiff_t r, std::ptrdiff_t) { gauss_seidel_rows(st, b.data(), x.data(), colour, omega, r, r + 1); });
    });
  }
  // One Gauss–Seidel sweep: the colour `first` on every cell, then the other colour, in one
  // pass over the layers (layer_wavefront). The same bits as gauss_seidel_colour(first)
  // followed by gauss_seidel_colour(1 − first): a cell of the second colour reads only
  // first-colour values (and its own), final once its layer and the two beside it have had
  // the first half; the first half of a layer reads second-colour values of layers whose
  // second half has not run yet.
  void gauss_seidel_sweep(const std::vector<double>& b, std::vector<double>& x, int first, double omega) const {
    const std::ptrdiff_t per = rows_per_layer();
    with_stencil([&](const auto& st) {
      layer_wavefront(
          layers(), size,
          [&](std::ptrdiff_t L) { gauss_seidel_rows(st, b.data(), x.data(), first, omega, L * per, (L + 1) * per); },
          [&](std::ptrdiff_t L) { gauss_seidel_rows(st, b.data(), x.data(), 1 - first, omega, L * per, (L + 1) * per); });
    });
  }
  // The first red half sweep from x = 0: red cells only see black neighbours, which are 0, so
  // x_red = D⁻¹ b. Writes every red interior cell; with the black half sweep that follows,
  // x is fully defined without zeroing it first. The solvers use the one-pass
  // gauss_seidel_sweep_from_zero below; this half sweep is what the tests compare it with.
  void gauss_seidel_red_from_zero(const std::vector<double>& b, std::vector<double>& x) const {
    with_stencil([&](const auto& st) {
      for_rows([&](std::ptrdiff_t r, std::ptrdiff_t) { red_from_zero_rows(st, b.data(), x.data(), r, r + 1); });
    });
  }
  // gauss_seidel_red_from_zero, then the black half sweep, in one pass (as gauss_seidel_sweep).
  void gauss_seidel_sweep_from_zero(const std::vector<double>& b, std::vector<double>& x) const {
    const std::ptrdiff_t per = rows_per_layer();
    with_stencil([&](const auto& st) {
      layer_wavefront(
          layers(), size, [&](std::ptrdiff_t L) { red_from_zero_rows(st, b.data(), x.data(), L * per, (L + 1) * per); },
          [&](std::ptrdiff_t L) { gauss_seidel_rows(st, b.data(), x.data(), 1, 1.0, L * per, (L + 1) * per); });
    });
  }
  // The half sweep of one colour on rows [r0, r1).
  template <class St>
  void gauss_seidel_rows(const St& st, const double* bp, double* xp, int colour, double omega, std::ptrdiff_t r0,
                         std::ptrdiff_t r1) const {
    const bool plain = omega == 1.0;
    std::ptrdiff_t strides[Dim];
    for (int a = 0; a < Dim; ++a) strides[a] = stride[a];
    for (std::ptrdiff_t r = r0; r < r1; ++r) {
      const std::ptrdiff_t base = row_base[static_cast<std::size_t>(r)];
      const std::ptrdiff_t first = (colour + row_parity[static_cast<std::size_t>(r)]) & 1;
      if (plain && std::is_same_v<St, UnitStencil>) {
        unit_gauss_seidel_row<Dim>(xp, bp, inv_diag.data(), base + first, base + n[0], strides);
      } else if (plain) {
        for (std::ptrdiff_t c = base + first; c < base + n[0]; c += 2) xp[c] = st.inv_diag(c) * (bp[c] + st.sum(xp, c));
      } else {
        for (std::ptrdiff_t c = base + first; c < base + n[0]; c += 2) {
          const double gs = st.inv_diag(c) * (bp[c] + st.sum(xp, c));
          xp[c] = xp[c] + omega * (gs - xp[c]);
        }
      }
    }
  }
  // x_red = D⁻¹ b on rows [r0, r1).
  template <class St>
  void red_from_zero_rows(const St& st, const double* bp, double* xp, std::ptrdiff_t r0, std::ptrdiff_t r1) const {
    for (std::ptrdiff_t r = r0; r < r1; ++r) {
      const std::ptrdiff_t base = row_base[static_cast<std::size_t>(r)];
      const std::ptrdiff_t first = row_parity[static_cast<std::size_t>(r)] & 1;
      for (std::ptrdiff_t c = base + first; c < base + n[0]; c += 2) xp[c] = st.inv_diag(c) * bp[c];
    }
  }
  // Removes the mean of v over each connected region (projects onto the range of A) and
  // returns the largest change |before − after| over the cells with an equation (diag > 0).
  // One region (the usual case) is summed as blocked_sum associates; several in index order.
  double remove_null_space(std::vector<double>& v) const {
    std::vector<double> mean(static_cast<std::size_t>(components), 0.0);
    if (components == 1) {
      mean[0] = blocked_sum(size, [&](std::ptrdiff_t c) { return component[c] >= 0 ? v[c] : 0.0; });
    } else {
      for (std::ptrdiff_t c = 0; c < size; ++c)
        if (component[c] >= 0) mean[static_cast<std::size_t>(component[c])] += v[c];
    }
    for (int k = 0; k < components; ++k)
      mean[static_cast<std::size_t>(k)] /= static_cast<double>(component_size[static_cast<std::size_t>(k)]);
    // The subtraction, with the largest change as a blocked maximum (f runs once per cell).
    return blocked_max(size, [&](std::ptrdiff_t c) {
      if (component[c] < 0) return 0.0;
      const double before = v[c];
      v[c] -= mean[static_cast<std::size_t>(component[c])];
      return diag[c] > 0 ? std::abs(before - v[c]) : 0.0;
    }, 0.0);
  }
};

inline double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return blocked_sum(static_cast<std::ptrdiff_t>(a.size()), [&](std::ptrdiff_t i) { return a[i] * b[i]; });
}
inline double norm2(const std::vector<double>& a) { return std::sqrt(dot(a, a)); }
inline double max_abs(const std::vector<double>& a) {
  return blocked_max(static_cast<std::ptrdiff_t>(a.size()), [&](std::ptrdiff_t i) { return std::abs(a[i]); }, 0.0);
}

// The fine-level system of a grid with the given solid mask (cells, axis 0 fastest).
template <int Dim>
PoissonLevel<Dim> build_fine_level(const IVec<Dim>& n, const std::vector<std::uint8_t>& solid) {
  PoissonLevel<Dim> L;
  L.allocate(n);
  Field<Dim> shape(n, RVec<Dim>(0.5));
  shape.data.clear();
  auto fluid = [&](const IVec<Dim>& c) {
    for (int a = 0; a < Dim; ++a)
      if (c[a] < 0 || c[a] >= n[a]) return false;
    return solid[static_cast<std::size_t>(shape.index(c))] == 0;
  };
  for (std::ptrdiff_t id = 0; id < volume<Dim>(n); ++id) {
    const IVec<Dim> c = shape.coord(id);
    if (!fluid(c)) continue;
    const std::ptrdiff_t p = L.padded(c);
    for (int a = 0; a < Dim; ++a)
      if (fluid(c + unit<Dim>(a))) L.cp[a][p] = 1.0;
  }
  L.finalize();
  L.unit_links = true;
  return L;
}

// Memory estimates before anything is allocated (the harness refuses a case that would not
// fit): cells of the padded lattice, and the bytes of a PoissonLevel of n interior cells
// (allocate(): diag, inv_diag, Dim link arrays, link_count, active and component per padded
// cell; row_base and row_parity per row), in doubles so that no product overflows.
template <int Dim>
double padded_cell_count(const IVec<Dim>& n) {
  double cells = 1;
  for (int a = 0; a < Dim; ++a) cells *= n[a] + 2.0;
  return cells;
}
template <int Dim>
double poisson_level_bytes(const IVec<Dim>& n) {
  double rows = 1;
  for (int a = 1; a < Dim; ++a) rows *= n[a];
  return padded_cell_count<Dim>(n) * (8 + 8 + 8.0 * Dim + 1 + 1 + 4) + rows * (8 + 1);
}

}  // namespace lumiflow::euler
