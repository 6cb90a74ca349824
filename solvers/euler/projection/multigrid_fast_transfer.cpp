#include "euler/projection/multigrid_fast_transfer.h"

#include <algorithm>
#include <cstdint>

namespace lumiflow::euler::fast {
namespace {

// The prolongation weights of one fine cell: per axis (own, other) coarse padded offsets and
// weights (¾, ¼), or (1, 0) when the ¼ neighbour is absent or not linked.
template <int Dim>
struct CellWeights {
  std::ptrdiff_t off[Dim][2];
  double w[Dim][2];
};


template <int Dim>
inline std::ptrdiff_t fine_base(const PoissonLevel<Dim>& F, std::ptrdiff_t r, int* coord) {
  std::ptrdiff_t rest = r;
  for (int a = 1; a < Dim; ++a) {
    coord[a] = static_cast<int>(rest % F.n[a]);
    rest /= F.n[a];
  }
  return F.row_base[static_cast<std::size_t>(r)];
}

// One fine row's view of the coarse grid: its padded base index, and per axis a ≥ 1 the
// padded offsets of its own and its ¼-neighbour coarse rows. `separable` says that the row's
// interior cells (all ¼ neighbours linked) can be handled separably: the ¼ row exists on
// every axis a ≥ 1 and the coarse row fits the stack buffer.
template <int Dim>
struct RowContext {
  std::ptrdiff_t base = 0;
  std::ptrdiff_t row_off[2][2] = {{0, 0}, {0, 0}};  // (axis 1, axis 2) × (own, other)
  bool separable = false;
  // The 2^(Dim−1) coarse rows (axes ≥ 1 own/other) and their full weights.
  std::ptrdiff_t corner_off[1 << (Dim - 1)];
  double corner_w[1 << (Dim - 1)];

  RowContext(const PoissonLevel<Dim>& F, const PoissonLevel<Dim>& C, const MultigridTransfer<Dim>& t,
             std::ptrdiff_t r) {
    int rc[Dim];
    base = fine_base(F, r, rc);
    separable = C.np[0] <= kMaxCoarseRow;
    for (int a = 1; a < Dim; ++a) {
      const int own = t.own[a][static_cast<std::size_t>(rc[a])], other = t.other[a][static_cast<std::size_t>(rc[a])];
      row_off[a - 1][0] = (own + 1) * C.stride[a];
      row_off[a - 1][1] = (other + 1) * C.stride[a];
      separable = separable && other != own;
    }
    for (int k = 0; k < (1 << (Dim - 1)); ++k) {
      corner_off[k] = 0;
      corner_w[k] = 1.0;
      for (int a = 1; a < Dim; ++a) {
        const int side = (k >> (a - 1)) & 1;
        corner_off[k] += row_off[a - 1][side];
        corner_w[k] *= side ? 0.25 : 0.75;
      }
    }
  }
};

// The weights of a fine cell with x offsets own0/other0 and allowed bits m on `row`.
template <int Dim>
inline void fill_cell_weights(const RowContext<Dim>& row, std::ptrdiff_t own0, std::ptrdiff_t other0, unsigned m,
                                     CellWeights<Dim>& cw) {
  cw.off[0][0] = own0;
  cw.off[0][1] = other0;
  for (int a = 0; a < Dim; ++a) {
    if (a > 0) {
      cw.off[a][0] = row.row_off[a - 1][0];
      cw.off[a][1] = row.row_off[a - 1][1];
    }
    const bool use = (m >> a) & 1u;
    cw.w[a][0] = use ? 0.75 : 1.0;
    cw.w[a][1] = use ? 0.25 : 0.0;
  }
}

// Σ of the 2^Dim weighted coarse values around a fine cell (the prolongation of one cell).
template <int Dim>
inline double gather_weighted(const double* in, const CellWeights<Dim>& cw) {
  double s = 0.0;
  if constexpr (Dim == 2) {
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 2; ++a) s += cw.w[1][b] * cw.w[0][a] * in[cw.off[1][b] + cw.off[0][a]];
  } else {
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < 2; ++b) {
        const double wcb = cw.w[2][c] * cw.w[1][b];
        const std::ptrdiff_t o = cw.off[2][c] + cw.off[1][b];
        for (int a = 0; a < 2; ++a) s += wcb * cw.w[0][a] * in[o + cw.off[0][a]];
      }
  }
  return s;
}

// Visits every fine cell of one fine row with its weights: f(fine padded index, weights).
// On a separable row, a cell whose ¼ neighbours are all linked (the interior) goes to
// interior(fine padded index, own x offset, other x offset) instead, without the weights
// being filled: the callers' separable paths need only the x offsets there.
template <int Dim, class Interior, class Fn>
inline void for_row_weights(const PoissonLevel<Dim>& F, const MultigridTransfer<Dim>& t,
                                   const RowContext<Dim>& row, Interior&& interior, Fn&& f) {
  CellWeights<Dim> cw;
  constexpr unsigned kAll = (1u << Dim) - 1u;
  for (int i = 0; i < F.n[0]; ++i) {
    const std::ptrdiff_t fid = row.base + i;
    if (!F.active[static_cast<std::size_t>(fid)]) continue;
    const unsigned m = t.allowed[static_cast<std::size_t>(fid)];
    const std::ptrdiff_t own0 = t.own[0][static_cast<std::size_t>(i)] + 1, other0 = t.other[0][static_cast<std::size_t>(i)] + 1;
    if (m == kAll && row.separable) {
      interior(fid, own0, other0);
      continue;
    }
    fill_cell_weights<Dim>(row, own0, other0, m, cw);
    f(fid, cw);
  }
}

// The scatter of one fine cell's value v with its 2^Dim weights into the coarse vector.
template <int Dim>
inline void scatter_weighted(double* out, const CellWeights<Dim>& cw, double v) {
  if constexpr (Dim == 2) {
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 2; ++a) out[cw.off[1][b] + cw.off[0][a]] += cw.w[1][b] * cw.w[0][a] * v;
  } else {
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < 2; ++b) {
        const double wcb = cw.w[2][c] * cw.w[1][b];
        const std::ptrdiff_t o = cw.off[2][c] + cw.off[1][b];
        for (int a = 0; a < 2; ++a) out[o + cw.off[0][a]] += wcb * cw.w[0][a] * v;
      }
  }
}

// r = b − A x at fine cell c: the expression of PoissonLevel::residual, so the same bits.
template <class Stencil>
inline double residual_at(const Stencil& st, const double* bp, const double* xp, std::ptrdiff_t c) {
  return bp[c] - (st.diag(c) * xp[c] - st.sum(xp, c));
}

// On a separable row whose x axis is halved: f(i, weights) for the cells with an equation
// that are not interior (their ¼ neighbours are not all used), in x order.
template <int Dim, class Fn>
inline void for_edge_cells(const PoissonLevel<Dim>& F, const MultigridTransfer<Dim>& t,
                                  const RowContext<Dim>& row, Fn&& f) {
  const std::uint8_t* interior = t.interior.data() + row.base;
  CellWeights<Dim> cw;
  for (int i = 0; i < F.n[0]; ++i) {
    const std::ptrdiff_t c = row.base + i;
    if (interior[i] || !F.active[static_cast<std::size_t>(c)]) continue;
    fill_cell_weights<Dim>(row, t.own[0][static_cast<std::size_t>(i)] + 1, t.other[0][static_cast<std::size_t>(i)] + 1,
                           t.allowed[static_cast<std::size_t>(c)], cw);
    f(i, cw);
  }
}

// restrict_with's work on one separable fine row whose x axis is halved, in three passes with
// no per-cell dispatch:
//  1. the residuals of the interior cells into V (V[i + 1] for fine cell i; 0 for every other
//     cell, and at both ends);
//  2. the other cells with an equation scatter their 2^Dim weighted residuals, in x order;
//  3. coarse cell I takes ¼, ¾, ¾, ¼ of fine cells 2I−1, 2I, 2I+1, 2I+2 (T[I + 1], summed in
//     that order), and T goes into the 2^(Dim−1) coarse rows with their full weights.
// These are the sums, in the same order, that the cell-by-cell scatter forms: a fine cell's
// contributions reach T in x order, and the zeros that V holds for the other cells add +0·¼ to
// sums that start at +0, which changes no bit.
template <int Dim, class Stencil>
void restrict_row_halved(const PoissonLevel<Dim>& F, const PoissonLevel<Dim>& C,
                                const MultigridTransfer<Dim>& t, const RowContext<Dim>& row,
                                const Stencil& st, const double* bp, const double* xp, double* out) {
  const int nx = F.n[0];
  const std::ptrdiff_t base = row.base;
  const std::uint8_t* interior = t.interior.data() + base;
  double V[2 * kMaxCoarseRow + 4];
  V[0] = V[nx + 1] = V[nx + 2] = 0.0;
  for (int i = 0; i < nx; ++i) {
    const double r = residual_at(st, bp, xp, base + i);  // formed on every cell, then selected
    V[i + 1] = interior[i] ? r : 0.0;
  }
  for_edge_cells<Dim>(F, t, row, [&](int i, const CellWeights<Dim>& cw) {
    scatter_weighted<Dim>(out, cw, residual_at(st, bp, xp, base + i));
  });
  double T[kMaxCoarseRow];
  const int ncx = C.n[0];
  T[0] = T[ncx + 1] = 0.0;
  for (int I = 0; I < ncx; ++I)
    T[I + 1] = (((0.0 + 0.25 * V[2 * I]) + 0.75 * V[2 * I + 1]) + 0.75 * V[2 * I + 2]) + 0.25 * V[2 * I + 3];
  for (int corner = 0; corner < (1 << (Dim - 1)); ++corner) {
    double* o = out + row.corner_off[corner];
    const double w = row.corner_w[corner];
    for (std::ptrdiff_t I = 0; I < C.np[0]; ++I) o[I] += w * T[I];
  }
}

template <int Dim, class Stencil>
void restrict_with(const PoissonLevel<Dim>& F, const PoissonLevel<Dim>& C, const MultigridTransfer<Dim>& t,
                   const Stencil& st, const std::vector<double>& fb, const std::vector<double>& fx,
                   std::vector<double>& cb) {
  const double* xp = fx.data();
  std::fill(cb.begin(), cb.end(), 0.0);
  double* out = cb.data();
  const std::ptrdiff_t rows_per_plane = F.rows() / F.n[Dim - 1];
  for (int colour = 0; colour < 3; ++colour) {
    const std::ptrdiff_t planes = (t.planes - colour + 2) / 3;
    maybe_parallel_for(planes, F.size / 3, [&](std::ptrdiff_t q) {
      const int K = colour + 3 * static_cast<int>(q);
      for (int k : t.fine_planes[static_cast<std::size_t>(K)])
        for (std::ptrdiff_t rr = 0; rr < rows_per_plane; ++rr) {
          const RowContext<Dim> row(F, C, t, k * rows_per_plane + rr);
          if (row.separable && t.x_halved) {
            restrict_row_halved(F, C, t, row, st, fb.data(), xp, out);
            continue;
          }
          // Interior cells are restricted separably: along x into the row buffer T, then T
          // into the 2^(Dim−1) coarse rows with their full weights; the others scatter their
          // 2^Dim weighted values directly.
          double T[kMaxCoarseRow];
          if (row.separable) std::fill(T, T + C.np[0], 0.0);
          for_row_weights<Dim>(F, t, row, [&](std::ptrdiff_t fid, std::ptrdiff_t own, std::ptrdiff_t other) {
            const double v = residual_at(st, fb.data(), xp, fid);
            T[own] += 0.75 * v;
            T[other] += 0.25 * v;
          }, [&](std::ptrdiff_t fid, const CellWeights<Dim>& cw) {
            scatter_weighted<Dim>(out, cw, residual_at(st, fb.data(), xp, fid));
          });
          if (row.separable)
            for (int corner = 0; corner < (1 << (Dim - 1)); ++corner) {
              double* o = out + row.corner_off[corner];
              const double w = row.corner_w[corner];
              for (std::ptrdiff_t I = 0; I < C.np[0]; ++I) o[I] += w * T[I];
            }
        }
    });
  }
  C.for_rows([&](std::ptrdiff_t, std::ptrdiff_t base) {
    for (std::ptrdiff_t c = base; c < base + C.n[0]; ++c)
      if (C.diag[c] <= 0) out[c] = 0.0;
  });
}

}  // namespace

template <int Dim>
void restrict_residual(const TransferLevels<Dim>& levels, const std::vector<double>& fb, const std::vector<double>& fx,
                       std::vector<double>& cb) {
  const PoissonLevel<Dim>& F = levels.fine;
  const PoissonLevel<Dim>& C = levels.coarse;
  const MultigridTransfer<Dim>& t = levels.transfer;
  // b_c = Pᵀ r with r = b − A x evaluated where it is scattered (the same expression as
  // PoissonLevel::residual, so the same bits, without writing and re-reading r), as a
  // scatter from the fine cells. Fine planes of coarse plane K (last axis) write to coarse
  // planes K-1..K+1, so planes K ≡ colour (mod 3) are independent; each coarse value receives
  // its contributions in a fixed order (deterministic for any thread count).
  F.with_stencil([&](const auto& st) { restrict_with(F, C, t, st, fb, fx, cb); });
}

template <int Dim>
void prolong_add(const TransferLevels<Dim>& levels, const std::vector<double>& cx, std::vector<double>& fx) {
  const PoissonLevel<Dim>& F = levels.fine;
  const PoissonLevel<Dim>& C = levels.coarse;
  const MultigridTransfer<Dim>& t = levels.transfer;
  const double* in = cx.data();
  maybe_parallel_for(F.rows(), F.size, [&](std::ptrdiff_t r) {
    const RowContext<Dim> row(F, C, t, r);
    // Interior cells are interpolated separably: the 2^(Dim−1) coarse rows are first
    // combined with their full weights into R, then each cell takes ¾ R[own] + ¼ R[other].
    double R[kMaxCoarseRow];
    if (row.separable) {
      std::fill(R, R + C.np[0], 0.0);
      for (int corner = 0; corner < (1 << (Dim - 1)); ++corner) {
        const double* o = in + row.corner_off[corner];
        const double w = row.corner_w[corner];
        for (std::ptrdiff_t I = 0; I < C.np[0]; ++I) R[I] += w * o[I];
      }
    }
    if (row.separable && t.x_halved) {
      // x halved: fine cells 2I and 2I+1 take ¾ of coarse cell I and ¼ of I−1 and I+1
      // (padded R indices I+1, I, I+2) in one pass with no per-cell dispatch; the cells that
      // are not interior keep their value in it and are done after it, one by one.
      const std::uint8_t* interior = t.interior.data() + row.base;
      double* x = fx.data() + row.base;
      for (int i = 0; i < F.n[0]; ++i) {
        const int I = i >> 1;
        const double add = 0.75 * R[I + 1] + 0.25 * R[(i & 1) ? I + 2 : I];
        x[i] = interior[i] ? x[i] + add : x[i];
      }
      for_edge_cells<Dim>(F, t, row, [&](int i, const CellWeights<Dim>& cw) { x[i] += gather_weighted<Dim>(in, cw); });
      return;
    }
    for_row_weights<Dim>(F, t, row, [&](std::ptrdiff_t fid, std::ptrdiff_t own, std::ptrdiff_t other) {
      fx[fid] += 0.75 * R[own] + 0.25 * R[other];
    }, [&](std::ptrdiff_t fid, const CellWeights<Dim>& cw) { fx[fid] += gather_weighted<Dim>(in, cw); });
  });
}

#define LUMIFLOW_FAST_TRANSFER(Dim)                                                                      \
  template void restrict_residual<Dim>(const TransferLevels<Dim>&, const std::vector<double>&,           \
                                       const std::vector<double>&, std::vector<double>&);                \
  template void prolong_add<Dim>(const TransferLevels<Dim>&, const std::vector<double>&, std::vector<double>&);
LUMIFLOW_FAST_TRANSFER(2)
LUMIFLOW_FAST_TRANSFER(3)
#undef LUMIFLOW_FAST_TRANSFER

}  // namespace lumiflow::euler::fast
