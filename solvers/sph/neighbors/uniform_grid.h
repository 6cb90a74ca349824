// Neighbour search on a uniform grid of cell size ≥ the search radius (Green 2008,
// "Particle Simulation using CUDA"; Ihmsen et al. 2011, "A parallel SPH implementation on
// multi-core CPUs"): particles are bucketed by a counting sort on their cell index (O(n),
// stable, no std::sort as in the seed's updateBlockInfo), and a query visits the 3^Dim
// cells around a point. Cells are numbered x-fastest, so the three cells along x of each
// (y, z) row are contiguous in the sorted order and are scanned as one index range.
//
// The grid covers [lo, hi]; points outside are clamped to the border cells, which keeps
// the search exact (clamping never separates two points closer than one cell) and only
// costs speed when many points are outside.
//
// find_neighbors() builds one neighbour list per step (compressed rows, j ≠ i when the
// query set is the grid's own set), shared by the density and the force passes. The list
// of each particle is in a fixed order (cell rows, then the stable sort order within a cell),
// independent of the thread count.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/parallel.h"
#include "sph/particles/particle_loops.h"
#include "core/vec.h"

namespace lumiflow::sph {

template <int Dim>
class UniformGrid {
 public:
  // Rebuilds the grid over points x[0..n) in the box [lo, hi] with the given cell size.
  void build(const Vec<Dim>* x, std::size_t n, const Vec<Dim>& lo, const Vec<Dim>& hi, double cell_size) {
    lo_ = lo;
    inv_cell_ = 1.0 / cell_size;
    std::size_t cells = 1;
    for (int a = 0; a < Dim; ++a) {
      dims_[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) * inv_cell_)));
      cells *= static_cast<std::size_t>(dims_[a]);
    }
    cell_of_.resize(n);
    for_each_particle(static_cast<std::ptrdiff_t>(n), [&](std::ptrdiff_t i) {
      cell_of_[static_cast<std::size_t>(i)] = cell_index(cell_coords(x[i]));
    });
    // Counting sort: histogram, exclusive prefix sum, stable scatter.
    cell_start_.assign(cells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    sorted_.resize(n);
    sorted_x_.resize(n);
    cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t slot = cursor_[cell_of_[i]]++;
      sorted_[slot] = static_cast<std::uint32_t>(i);
      sorted_x_[slot] = x[i];
    }
  }

  // The sorted-index ranges [b, e) of the 3^Dim cells around p: 3^(Dim−1) rows of three
  // contiguous cells. Returns the number of ranges written to `ranges`.
  static constexpr int kMaxRanges = Dim == 2 ? 3 : 9;
  int candidate_ranges(const Vec<Dim>& p, std::array<std::pair<std::uint32_t, std::uint32_t>, kMaxRanges>& ranges) const {
    const std::array<int, Dim> c = cell_coords(p);
    const int x0 = std::max(c[0] - 1, 0), x1 = std::min(c[0] + 1, dims_[0] - 1);
    int k = 0;
    auto row = [&](std::size_t row_base) {
      ranges[static_cast<std::size_t>(k++)] = {cell_start_[row_base + static_cast<std::size_t>(x0)],
                                               cell_start_[row_base + static_cast<std::size_t>(x1) + 1]};
    };
    if constexpr (Dim == 2) {
      for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, dims_[1] - 1); ++y)
        row(static_cast<std::size_t>(y) * static_cast<std::size_t>(dims_[0]));
    } else {
      for (int z = std::max(c[2] - 1, 0); z <= std::min(c[2] + 1, dims_[2] - 1); ++z)
        for (int y = std::max(c[1] - 1, 0); y <= std::min(c[1] + 1, dims_[1] - 1); ++y)
          row((static_cast<std::size_t>(z) * static_cast<std::size_t>(dims_[1]) + static_cast<std::size_t>(y)) *
              static_cast<std::size_t>(dims_[0]));
    }
    return k;
  }

  // Calls f(j, x_j) for every point j in the 3^Dim cells around p (a superset of the
  // points within one cell size of p).
  template <class F>
  void for_each_candidate(const Vec<Dim>& p, F&& f) const {
    std::array<std::pair<std::uint32_t, std::uint32_t>, kMaxRanges> ranges;
    const int k = candidate_ranges(p, ranges);
    for (int r = 0; r < k; ++r)
      for (std::uint32_t s = ranges[static_cast<std::size_t>(r)].first; s < ranges[static_cast<std::size_t>(r)].second; ++s)
        f(sorted_[s], sorted_x_[s]);
  }

  // Sorted order and positions, for scans over candidate_ranges.
  const std::uint32_t* sorted_index() const { return sorted_.data(); }
  const Vec<Dim>* sorted_positions() const { return sorted_x_.data(); }

  std::size_t cell_count() const { return cell_start_.empty() ? 0 : cell_start_.size() - 1; }
  std::size_t size() const { return sorted_.size(); }
  // The points in cell-sorted order (for locality-friendly reordering).
  const std::vector<std::uint32_t>& sorted_order() const { return sorted_; }

 private:
  std::array<int, Dim> cell_coords(const Vec<Dim>& p) const {
    std::array<int, Dim> c{};
    for (int a = 0; a < Dim; ++a) {
      const double t = std::floor((p[a] - lo_[a]) * inv_cell_);
      // Clamp in floating point first so that far-away or non-finite points stay in range.
      c[a] = t >= 0.0 ? (t < dims_[a] - 1 ? static_cast<int>(t) : dims_[a] - 1) : 0;
    }
    return c;
  }
  std::uint32_t cell_index(const std::array<int, Dim>& c) const {
    std::size_t id = static_cast<std::size_t>(c[Dim - 1]);
    for (int a = Dim - 2; a >= 0; --a) id = id * static_cast<std::size_t>(dims_[a]) + static_cast<std::size_t>(c[a]);
    return static_cast<std::uint32_t>(id);
  }

  Vec<Dim> lo_{};
  double inv_cell_ = 1.0;
  std::array<int, Dim> dims_{};
  std::vector<std::uint32_t> cell_of_, cell_start_, cursor_, sorted_;
  std::vector<Vec<Dim>> sorted_x_;
};

// Compressed neighbour rows: the neighbours of query i are index[offset[i] .. offset[i+1]).
struct NeighborList {
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> index;
  std::vector<std::vector<std::uint32_t>> chunks;  // build scratch, kept to reuse its memory
  std::vector<std::size_t> chunk_used;             // entries of each chunk in use
  std::size_t pairs() const { return index.size(); }
  std::uint32_t begin(std::size_t i) const { return offset[i]; }
  std::uint32_t end(std::size_t i) const { return offset[i + 1]; }
};

// Points of `grid` within `radius` (r < radius) of each query q[0..nq). With exclude_self,
// the query set is the grid's set and j = i is left out.
template <int Dim>
void find_neighbors(const UniformGrid<Dim>& grid, const Vec<Dim>* q, std::size_t nq, double radius,
                    bool exclude_self, NeighborList& out) {
  // Fixed-size chunks (independent of the thread count), each filled by one thread, then
  // concatenated: one pass over the candidates instead of a count pass and a fill pass.
  constexpr std::size_t kChunk = 512;
  const std::size_t chunks = (nq + kChunk - 1) / kChunk;
  std::vector<std::vector<std::uint32_t>>& parts = out.chunks;
  if (parts.size() < chunks) parts.resize(chunks);
  out.offset.assign(nq + 1, 0);
  const double r2max = radius * radius;
  out.chunk_used.assign(chunks, 0);
  auto fill_chunk = [&](std::ptrdiff_t c) {
    std::vector<std::uint32_t>& part = parts[static_cast<std::size_t>(c)];
    std::size_t used = 0;
    const std::size_t b = static_cast<std::size_t>(c) * kChunk, e = std::min(nq, b + kChunk);
    std::array<std::pair<std::uint32_t, std::uint32_t>, UniformGrid<Dim>::kMaxRanges> ranges;
    const std::uint32_t* idx = grid.sorted_index();
    const Vec<Dim>* xs = grid.sorted_positions();
    for (std::size_t i = b; i < e; ++i) {
      const Vec<Dim> xi = q[i];
      const int k = grid.candidate_ranges(xi, ranges);
      std::size_t total = 0;
      for (int r = 0; r < k; ++r) total += ranges[static_cast<std::size_t>(r)].second - ranges[static_cast<std::size_t>(r)].first;
      // Room for every candidate (grown geometrically, never zero-filled per query).
      if (part.size() < used + total) part.resize(std::max(2 * part.size(), used + total));
      // Branch-free append: write every candidate, advance only on a hit (the accept test
      // is random for jittered particles and would mispredict about half the time).
      std::uint32_t* out_ptr = part.data() + used;
      std::size_t count = 0;
      const std::uint32_t self = exclude_self ? static_cast<std::uint32_t>(i) : UINT32_MAX;
      for (int r = 0; r < k; ++r)
        for (std::uint32_t s = ranges[static_cast<std::size_t>(r)].first; s < ranges[static_cast<std::size_t>(r)].second; ++s) {
          double d2 = 0.0;
          for (int a = 0; a < Dim; ++a) { const double d = xi[a] - xs[s][a]; d2 += d * d; }
          const std::uint32_t j = idx[s];
          out_ptr[count] = j;
          count += static_cast<std::size_t>((d2 < r2max) & (j != self));
        }
      used += count;
      out.offset[i + 1] = static_cast<std::uint32_t>(count);
    }
    out.chunk_used[static_cast<std::size_t>(c)] = used;
  };
  // Dynamic scheduling: chunk costs differ where the particles cluster.
  if (static_cast<std::ptrdiff_t>(nq) < kParallelGrain) {
    for (std::size_t c = 0; c < chunks; ++c) fill_chunk(static_cast<std::ptrdiff_t>(c));
  } else {
    parallel_for_dynamic(static_cast<std::ptrdiff_t>(chunks), fill_chunk);
  }
  for (std::size_t i = 0; i < nq; ++i) out.offset[i + 1] += out.offset[i];
  out.index.resize(out.offset[nq]);
  auto copy_chunk = [&](std::ptrdiff_t c) {
    const std::size_t b = static_cast<std::size_t>(c) * kChunk;
    const std::vector<std::uint32_t>& part = parts[static_cast<std::size_t>(c)];
    std::copy(part.begin(), part.begin() + static_cast<std::ptrdiff_t>(out.chunk_used[static_cast<std::size_t>(c)]),
              out.index.begin() + out.offset[b]);
  };
  if (static_cast<std::ptrdiff_t>(nq) < kParallelGrain) {
    for (std::size_t c = 0; c < chunks; ++c) copy_chunk(static_cast<std::ptrdiff_t>(c));
  } else {
    parallel_for(static_cast<std::ptrdiff_t>(chunks), copy_chunk);
  }
}

}  // namespace lumiflow::sph
