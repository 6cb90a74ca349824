#include "euler/projection/multigrid.h"

#include <algorithm>

namespace lumiflow::euler {

template <int Dim>
void Multigrid<Dim>::build(const PoissonLevel<Dim>& fine, int smoothing) {
  fine_ = &fine;
  smoothing_ = smoothing;
  coarse_.clear();
  transfer_.clear();
  const PoissonLevel<Dim>* f = &fine;
  while (true) {
    IVec<Dim> ratio, nc;
    bool any = false;
    for (int a = 0; a < Dim; ++a) {
      ratio[a] = f->n[a] >= 4 ? 2 : 1;
      nc[a] = ratio[a] == 2 ? (f->n[a] + 1) / 2 : f->n[a];
      any = any || ratio[a] == 2;
    }
    if (!any) break;
    PoissonLevel<Dim> c;
    c.allocate(nc);
    // Rediscretised coarse links: fine links that cross a coarse face, divided by r_a.
    Field<Dim> fshape(f->n, RVec<Dim>(0.5));
    fshape.data.clear();
    for (std::ptrdiff_t id = 0; id < volume<Dim>(f->n); ++id) {
      const IVec<Dim> fc = fshape.coord(id);
      const std::ptrdiff_t fp = f->padded(fc);
      IVec<Dim> cc;
      for (int a = 0; a < Dim; ++a) cc[a] = fc[a] / ratio[a];
      const std::ptrdiff_t cpid = c.padded(cc);
      for (int a = 0; a < Dim; ++a) {
        const double w = f->cp[a][fp];
        if (w <= 0 || fc[a] + 1 >= f->n[a]) continue;
        if ((fc[a] + 1) / ratio[a] != cc[a]) c.cp[a][cpid] += w / ratio[a];
      }
    }
    c.finalize();
    Transfer t;
    for (int a = 0; a < Dim; ++a) {
      t.own[a].resize(static_cast<std::size_t>(f->n[a]));
      t.other[a].resize(static_cast<std::size_t>(f->n[a]));
      for (int i = 0; i < f->n[a]; ++i) {
        const int I = i / ratio[a];
        int O = ratio[a] == 1 ? I : ((i % 2 == 0) ? I - 1 : I + 1);
        if (O < 0 || O >= nc[a]) O = I;
        t.own[a][static_cast<std::size_t>(i)] = I;
        t.other[a][static_cast<std::size_t>(i)] = O;
      }
    }
    t.x_halved = ratio[0] == 2;
    t.planes = nc[Dim - 1];
    t.fine_planes.assign(static_cast<std::size_t>(t.planes), {});
    for (int k = 0; k < f->n[Dim - 1]; ++k) t.fine_planes[static_cast<std::size_t>(k / ratio[Dim - 1])].push_back(k);
    t.allowed.assign(static_cast<std::size_t>(f->size), 0);
    t.interior.assign(static_cast<std::size_t>(f->size), 0);
    for (std::ptrdiff_t id = 0; id < volume<Dim>(f->n); ++id) {
      const IVec<Dim> fc = fshape.coord(id);
      const std::ptrdiff_t fp = f->padded(fc);
      std::uint8_t bits = 0;
      for (int a = 0; a < Dim; ++a) {
        if (t.other[a][static_cast<std::size_t>(fc[a])] == t.own[a][static_cast<std::size_t>(fc[a])]) continue;
        const double link = (fc[a] % 2 == 0) ? f->cp[a][fp - f->stride[a]] : f->cp[a][fp];
        if (link > 0) bits |= static_cast<std::uint8_t>(1u << a);
      }
      t.allowed[static_cast<std::size_t>(fp)] = bits;
      t.interior[static_cast<std::size_t>(fp)] = f->active[static_cast<std::size_t>(fp)] && bits == (1u << Dim) - 1u;
    }
    coarse_.push_back(std::move(c));
    transfer_.push_back(std::move(t));
    f = &coarse_.back();
  }
  const int L = levels();
  b_.assign(static_cast<std::size_t>(L), {});
  x_.assign(static_cast<std::size_t>(L), {});
  for (int l = 1; l < L; ++l) {
    b_[static_cast<std::size_t>(l)] = level(l).vector();
    x_[static_cast<std::size_t>(l)] = level(l).vector();
  }
}

template <int Dim>
void Multigrid<Dim>::smooth(int l, const std::vector<double>& b, std::vector<double>& x, bool forward,
                            int sweeps) const {
  const PoissonLevel<Dim>& A = level(l);
  for (int s = 0; s < sweeps; ++s) A.gauss_seidel_sweep(b, x, forward ? 0 : 1, 1.0);
}

// The prolongation weights of one fine cell: per axis (own, other) coarse padded offsets and
// weights (¾, ¼), or (1, 0) when the ¼ neighbour is absent or not linked.
template <int Dim>
struct CellWeights {
  std::ptrdiff_t off[Dim][2];
  double w[Dim][2];
};


template <int Dim>
static inline std::ptrdiff_t fine_base(const PoissonLevel<Dim>& F, std::ptrdiff_t r, int* coord) {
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
  static constexpr int kMaxCoarseRow = 1040;  // padded coarse cells per row for the buffer
  std::ptrdiff_t base = 0;
  std::ptrdiff_t row_off[2][2] = {{0, 0}, {0, 0}};  // (axis 1, axis 2) × (own, other)
  bool separable = false;
  // The 2^(Dim−1) coarse rows (axes ≥ 1 own/other) and their full weights.
  std::ptrdiff_t corner_off[1 << (Dim - 1)];
  double corner_w[1 << (Dim - 1)];

  RowContext(const PoissonLevel<Dim>& F, const PoissonLevel<Dim>& C, const typename Multigrid<Dim>::Transfer& t,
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
static inline void fill_cell_weights(const RowContext<Dim>& row, std::ptrdiff_t own0, std::ptrdiff_t other0, unsigned m,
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
static inline double gather_weighted(const double* in, const CellWeights<Dim>& cw) {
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
static inline void for_row_weights(const PoissonLevel<Dim>& F, const typename Multigrid<Dim>::Transfer& t,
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
static inline void scatter_weighted(double* out, const CellWeights<Dim>& cw, double v) {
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
static inline double residual_at(const Stencil& st, const double* bp, const double* xp, std::ptrdiff_t c) {
  return bp[c] - (st.diag(c) * xp[c] - st.sum(xp, c));
}

// On a separable row whose x axis is halved: f(i, weights) for the cells with an equation
// that are not interior (their ¼ neighbours are not all used), in x order.
template <int Dim, class Fn>
static inline void for_edge_cells(const PoissonLevel<Dim>& F, const typename Multigrid<Dim>::Transfer& t,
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
static void restrict_row_halved(const PoissonLevel<Dim>& F, const PoissonLevel<Dim>& C,
                                const typename Multigrid<Dim>::Transfer& t, const RowContext<Dim>& row,
                                const Stencil& st, const double* bp, const double* xp, double* out) {
  const int nx = F.n[0];
  const std::ptrdiff_t base = row.base;
  const std::uint8_t* interior = t.interior.data() + base;
  double V[2 * RowContext<Dim>::kMaxCoarseRow + 4];
  V[0] = V[nx + 1] = V[nx + 2] = 0.0;
  for (int i = 0; i < nx; ++i) {
    const double r = residual_at(st, bp, xp, base + i);  // formed on every cell, then selected
    V[i + 1] = interior[i] ? r : 0.0;
  }
  for_edge_cells<Dim>(F, t, row, [&](int i, const CellWeights<Dim>& cw) {
    scatter_weighted<Dim>(out, cw, residual_at(st, bp, xp, base + i));
  });
  double T[RowContext<Dim>::kMaxCoarseRow];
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

template <int Dim>
void Multigrid<Dim>::restrict_residual(int l, const std::vector<double>& fb, const std::vector<double>& fx,
                                       std::vector<double>& cb) const {
  // b_c = Pᵀ r with r = b − A x evaluated where it is scattered (the same expression as
  // PoissonLevel::residual, so the same bits, without writing and re-reading r), as a
  // scatter from the fine cells. Fine planes of coarse plane K (last axis) write to coarse
  // planes K-1..K+1, so planes K ≡ colour (mod 3) are independent; each coarse value receives
  // its contributions in a fixed order (deterministic for any thread count).
  const PoissonLevel<Dim>& F = level(l);
  F.with_stencil([&](const auto& st) { restrict_with(l, st, fb, fx, cb); });
}

template <int Dim>
template <class Stencil>
void Multigrid<Dim>::restrict_with(int l, const Stencil& st, const std::vector<double>& fb, const std::vector<double>& fx,
                                   std::vector<double>& cb) const {
  const PoissonLevel<Dim>& F = level(l);
  const double* xp = fx.data();
  const PoissonLevel<Dim>& C = level(l + 1);
  const Transfer& t = transfer_[static_cast<std::size_t>(l)];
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
          double T[RowContext<Dim>::kMaxCoarseRow];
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

template <int Dim>
void Multigrid<Dim>::prolong_add(int l, const std::vector<double>& cx, std::vector<double>& fx) const {
  const PoissonLevel<Dim>& F = level(l);
  const PoissonLevel<Dim>& C = level(l + 1);
  const Transfer& t = transfer_[static_cast<std::size_t>(l)];
  const double* in = cx.data();
  maybe_parallel_for(F.rows(), F.size, [&](std::ptrdiff_t r) {
    const RowContext<Dim> row(F, C, t, r);
    // Interior cells are interpolated separably: the 2^(Dim−1) coarse rows are first
    // combined with their full weights into R, then each cell takes ¾ R[own] + ¼ R[other].
    double R[RowContext<Dim>::kMaxCoarseRow];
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

template <int Dim>
void Multigrid<Dim>::cycle(int l, const std::vector<double>& b, std::vector<double>& x) {
  const PoissonLevel<Dim>& A = level(l);
  if (l == levels() - 1) {
    std::fill(x.begin(), x.end(), 0.0);
    smooth(l, b, x, true, 20);
    smooth(l, b, x, false, 20);
    return;
  }
  // Pre-smoothing from x = 0 (the first red half sweep needs no zeroed x, see
  // gauss_seidel_red_from_zero): identical to zeroing x and sweeping.
  A.gauss_seidel_sweep_from_zero(b, x);
  smooth(l, b, x, true, smoothing_ - 1);
  restrict_residual(l, b, x, b_[static_cast<std::size_t>(l + 1)]);
  cycle(l + 1, b_[static_cast<std::size_t>(l + 1)], x_[static_cast<std::size_t>(l + 1)]);
  prolong_add(l, x_[static_cast<std::size_t>(l + 1)], x);
  smooth(l, b, x, false, smoothing_);
}

template <int Dim>
void Multigrid<Dim>::vcycle(const std::vector<double>& r, std::vector<double>& z) {
  cycle(0, r, z);
}

template class Multigrid<2>;
template class Multigrid<3>;

}  // namespace lumiflow::euler
