// Unpreconditioned conjugate gradients (M = I): the reference point for the preconditioners.
#include "euler/projection/pcg.h"
#include "euler/projection/solvers_impl.h"

namespace lumiflow::euler::detail {
namespace {

template <int Dim>
class PlainCg final : public PoissonSolver<Dim> {
 public:
  explicit PlainCg(const PoissonParams& p) : tol_(p.tolerance), max_it_(iteration_limit(p, 2000)) {}
  std::string name() const override { return "cg"; }
  void setup(const PoissonLevel<Dim>&) override {}
  PoissonStats solve(const PoissonLevel<Dim>& A, const std::vector<double>& b, std::vector<double>& x,
                     const PoissonMonitor& monitor) override {
    return pcg(A, b, x, tol_, max_it_, work_, [](const std::vector<double>& r, std::vector<double>& z) { z = r; },
               monitor);
  }

 private:
  double tol_;
  int max_it_;
  PcgWork work_;
};

}  // namespace

template <int Dim>
std::unique_ptr<PoissonSolver<Dim>> make_cg(const PoissonParams& p) {
  return std::make_unique<PlainCg<Dim>>(p);
}
template std::unique_ptr<PoissonSolver<2>> make_cg<2>(const PoissonParams&);
template std::unique_ptr<PoissonSolver<3>> make_cg<3>(const PoissonParams&);

}  // namespace lumiflow::euler::detail
