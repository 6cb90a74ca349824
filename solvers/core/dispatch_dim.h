// Calls a dimension-generic function with the dimension a case chose at run time:
//   dispatch_dim(p.dim, [&]<int Dim>() { run_dim<Dim>(p, ctx); });
// The dimension was validated when the parameters were read; any other value is a bug.
#pragma once
#include <stdexcept>
#include <string>
#include <utility>

namespace lumiflow {

template <class F>
decltype(auto) dispatch_dim(int dim, F&& f) {
  if (dim == 2) return std::forward<F>(f).template operator()<2>();
  if (dim == 3) return std::forward<F>(f).template operator()<3>();
  throw std::logic_error("dispatch_dim: dimension " + std::to_string(dim) + " (expected 2 or 3)");
}

}  // namespace lumiflow
