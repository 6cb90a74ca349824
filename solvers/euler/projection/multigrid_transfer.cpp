#include "euler/projection/multigrid_transfer.h"

#include <algorithm>

namespace lumiflow::euler {

template <int Dim>
MultigridTransfer<Dim> make_multigrid_transfer(const PoissonLevel<Dim>& f, const IVec<Dim>& ratio, const IVec<Dim>& nc) {
  MultigridTransfer<Dim> t;
  for (int a = 0; a < Dim; ++a) {
    t.own[a].resize(static_cast<std::size_t>(f.n[a]));
    t.other[a].resize(static_cast<std::size_t>(f.n[a]));
    for (int i = 0; i < f.n[a]; ++i) {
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
  for (int k = 0; k < f.n[Dim - 1]; ++k) t.fine_planes[static_cast<std::size_t>(k / ratio[Dim - 1])].push_back(k);
  t.allowed.assign(static_cast<std::size_t>(f.size), 0);
  t.interior.assign(static_cast<std::size_t>(f.size), 0);
  Field<Dim> fshape(f.n, RVec<Dim>(0.5));
  fshape.data.clear();
  for (std::ptrdiff_t id = 0; id < volume<Dim>(f.n); ++id) {
    const IVec<Dim> fc = fshape.coord(id);
    const std::ptrdiff_t fp = f.padded(fc);
    std::uint8_t bits = 0;
    for (int a = 0; a < Dim; ++a) {
      if (t.other[a][static_cast<std::size_t>(fc[a])] == t.own[a][static_cast<std::size_t>(fc[a])]) continue;
      const double link = (fc[a] % 2 == 0) ? f.cp[a][fp - f.stride[a]] : f.cp[a][fp];
      if (link > 0) bits |= static_cast<std::uint8_t>(1u << a);
    }
    t.allowed[static_cast<std::size_t>(fp)] = bits;
    t.interior[static_cast<std::size_t>(fp)] = f.active[static_cast<std::size_t>(fp)] && bits == (1u << Dim) - 1u;
  }
  return t;
}

namespace reference {
namespace {

// One fine row as the transfers see it: its padded base, the padded offsets of its own (0)
// and ¼-neighbour (1) coarse rows per axis a ≥ 1, and whether it has a row buffer.
template <int Dim>
struct FineRow {
  std::ptrdiff_t base = 0;
  std::ptrdiff_t row_offset[Dim][2] = {};
  bool buffered = false;

  FineRow(const PoissonLevel<Dim>& F, const PoissonLevel<Dim>& C, const MultigridTransfer<Dim>& t, std::ptrdiff_t r) {
    base = F.row_base[static_cast<std::size_t>(r)];
    buffered = C.np[0] <= kMaxCoarseRow;
    std::ptrdiff_t rest = r;
    for (int a = 1; a < Dim; ++a) {
      const auto i = static_cast<std::size_t>(rest % F.n[a]);
      rest /= F.n[a];
      row_offset[a][0] = (t.own[a][i] + 1) * C.stride[a];
      row_offset[a][1] = (t.other[a][i] + 1) * C.stride[a];
      buffered = buffered && t.own[a][i] != t.other[a][i];
    }
  }
  // The coarse row `corner` (bit a − 1: own or ¼ row on axis a ≥ 1) and its weight.
  std::ptrdiff_t corner_offset(int corner) const {
    std::ptrdiff_t o = 0;
    for (int a = 1; a < Dim; ++a) o += row_offset[a][(corner >> (a - 1)) & 1];
    return o;
  }
  double corner_weight(int corner) const {
    double w = 1.0;
    for (int a = 1; a < Dim; ++a) w *= ((corner >> (a - 1)) & 1) ? 0.25 : 0.75;
    return w;
  }
};

// The 2^Dim coarse cells of fine cell i of `row` with their weights P (bit a of k: own or
// ¼ neighbour on axis a; ¾/¼ where the ¼ neighbour is used, else 1/0), in the order the
// sums take them.
template <int Dim, class Fn>
void for_coarse_neighbours(const MultigridTransfer<Dim>& t, const FineRow<Dim>& row, int i, Fn&& f) {
  const unsigned used = t.allowed[static_cast<std::size_t>(row.base + i)];
  const std::ptrdiff_t x_offset[2] = {t.own[0][static_cast<std::size_t>(i)] + 1, t.other[0][static_cast<std::size_t>(i)] + 1};
  for (int k = 0; k < (1 << Dim); ++k) {
    double w = 1.0;
    std::ptrdiff_t o = x_offset[k & 1];
    for (int a = Dim - 1; a >= 0; --a) {
      const int side = (k >> a) & 1;
      const bool use = (used >> a) & 1u;
      w *= side ? (use ? 0.25 : 0.0) : (use ? 0.75 : 1.0);
      if (a > 0) o += row.row_offset[a][side];
    }
    f(o, w);
  }
}

template <int Dim>
bool in_row_buffer(const MultigridTransfer<Dim>& t, const FineRow<Dim>& row, int i) {
  return row.buffered && t.allowed[static_cast<std::size_t>(row.base + i)] == (1u << Dim) - 1u;
}

}  // namespace

template <int Dim>
void restrict_residual(const TransferLevels<Dim>& levels, const std::vector<double>& fine_b,
                       const std::vector<double>& fine_x, std::vector<double>& coarse_b) {
  const PoissonLevel<Dim>& F = levels.fine;
  const PoissonLevel<Dim>& C = levels.coarse;
  const MultigridTransfer<Dim>& t = levels.transfer;
  std::vector<double> r = F.vector();
  F.residual(fine_b, fine_x, r);
  std::fill(coarse_b.begin(), coarse_b.end(), 0.0);
  std::vector<double> T(static_cast<std::size_t>(C.np[0]));
  const std::ptrdiff_t rows_per_plane = F.rows() / F.n[Dim - 1];
  for (int colour = 0; colour < 3; ++colour)
    for (int K = colour; K < t.planes; K += 3)
      for (int k : t.fine_planes[static_cast<std::size_t>(K)])
        for (std::ptrdiff_t rr = 0; rr < rows_per_plane; ++rr) {
          const FineRow<Dim> row(F, C, t, k * rows_per_plane + rr);
          std::fill(T.begin(), T.end(), 0.0);
          for (int i = 0; i < F.n[0]; ++i) {
            const std::ptrdiff_t c = row.base + i;
            if (!F.active[static_cast<std::size_t>(c)]) continue;
            if (in_row_buffer(t, row, i)) {
              T[static_cast<std::size_t>(t.own[0][static_cast<std::size_t>(i)] + 1)] += 0.75 * r[c];
              T[static_cast<std::size_t>(t.other[0][static_cast<std::size_t>(i)] + 1)] += 0.25 * r[c];
            } else {
              for_coarse_neighbours(t, row, i, [&](std::ptrdiff_t o, double w) { coarse_b[o] += w * r[c]; });
            }
          }
          if (!row.buffered) continue;
          for (int corner = 0; corner < (1 << (Dim - 1)); ++corner)
            for (std::ptrdiff_t I = 0; I < C.np[0]; ++I)
              coarse_b[row.corner_offset(corner) + I] += row.corner_weight(corner) * T[static_cast<std::size_t>(I)];
        }
  for (std::ptrdiff_t c = 0; c < C.size; ++c)
    if (C.diag[c] <= 0) coarse_b[c] = 0.0;
}

template <int Dim>
void prolong_add(const TransferLevels<Dim>& levels, const std::vector<double>& coarse_x, std::vector<double>& fine_x) {
  const PoissonLevel<Dim>& F = levels.fine;
  const PoissonLevel<Dim>& C = levels.coarse;
  const MultigridTransfer<Dim>& t = levels.transfer;
  std::vector<double> R(static_cast<std::size_t>(C.np[0]));
  for (std::ptrdiff_t r = 0; r < F.rows(); ++r) {
    const FineRow<Dim> row(F, C, t, r);
    std::fill(R.begin(), R.end(), 0.0);
    if (row.buffered)
      for (int corner = 0; corner < (1 << (Dim - 1)); ++corner)
        for (std::ptrdiff_t I = 0; I < C.np[0]; ++I)
          R[static_cast<std::size_t>(I)] += row.corner_weight(corner) * coarse_x[row.corner_offset(corner) + I];
    for (int i = 0; i < F.n[0]; ++i) {
      const std::ptrdiff_t c = row.base + i;
      if (!F.active[static_cast<std::size_t>(c)]) continue;
      if (in_row_buffer(t, row, i)) {
        fine_x[c] += 0.75 * R[static_cast<std::size_t>(t.own[0][static_cast<std::size_t>(i)] + 1)] +
                     0.25 * R[static_cast<std::size_t>(t.other[0][static_cast<std::size_t>(i)] + 1)];
      } else {
        double s = 0.0;
        for_coarse_neighbours(t, row, i, [&](std::ptrdiff_t o, double w) { s += w * coarse_x[o]; });
        fine_x[c] += s;
      }
    }
  }
}

}  // namespace reference

#define LUMIFLOW_MULTIGRID_TRANSFER(Dim)                                                                     \
  template MultigridTransfer<Dim> make_multigrid_transfer<Dim>(const PoissonLevel<Dim>&, const IVec<Dim>&,   \
                                                               const IVec<Dim>&);                            \
  template void reference::restrict_residual<Dim>(const TransferLevels<Dim>&, const std::vector<double>&,      \
                                                  const std::vector<double>&, std::vector<double>&);         \
  template void reference::prolong_add<Dim>(const TransferLevels<Dim>&, const std::vector<double>&,          \
                                            std::vector<double>&);
LUMIFLOW_MULTIGRID_TRANSFER(2)
LUMIFLOW_MULTIGRID_TRANSFER(3)
#undef LUMIFLOW_MULTIGRID_TRANSFER

}  // namespace lumiflow::euler
