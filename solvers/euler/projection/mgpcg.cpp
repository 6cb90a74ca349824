// Multigrid-preconditioned CG: one symmetric V-cycle (multigrid.h) per CG iteration. The
// iteration count to a fixed relative residual stays flat as the grid grows.
#include "euler/projection/multigrid.h"
#include "euler/projection/pcg.h"
#include "euler/projection/solvers_impl.h"

namespace lumiflow::euler::detail {
namespace {

template <int Dim>
class MgPcg final : public PoissonSolver<Dim> {
 public:
  explicit MgPcg(const PoissonParams& p)
      : tol_(p.tolerance), max_it_(iteration_limit(p, 2000)), smoothing_(p.smoothing) {}
  std::string name() const override { return "mgpcg"; }
  void setup(const PoissonLevel<Dim>& A) override {
    mg_.build(A, smoothing_);
    ready_ = &A;
  }
  PoissonStats solve(const PoissonLevel<Dim>& A, const std::vector<double>& b, std::vector<double>& x,
                     const PoissonMonitor& monitor) override {
    if (ready_ != &A) setup(A);
    return pcg(A, b, x, tol_, max_it_, work_,
               [&](const std::vector<double>& r, std::vector<double>& z) { mg_.vcycle(r, z); }, monitor);
  }

 private:
  double tol_;
  int max_it_;
  int smoothing_;
  Multigrid<Dim> mg_;
  const PoissonLevel<Dim>* ready_ = nullptr;
  PcgWork work_;
};

}  // namespace

template <int Dim>
std::unique_ptr<PoissonSolver<Dim>> make_mgpcg(const PoissonParams& p) {
  return std::make_unique<MgPcg<Dim>>(p);
}
template std::unique_ptr<PoissonSolver<2>> make_mgpcg<2>(const PoissonParams&);
template std::unique_ptr<PoissonSolver<3>> make_mgpcg<3>(const PoissonParams&);

}  // namespace lumiflow::euler::detail
