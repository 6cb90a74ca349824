// Wall-clock time since construction (or the last restart), in seconds: the one timer of the
// solvers and drivers. Timings are never results: they go to timings.json, not to metrics.
#pragma once
#include <chrono>

namespace lumiflow {

class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  void restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

// Adds the time of a scope to `slot` (per-phase totals of a step).
class ScopedTimer {
 public:
  explicit ScopedTimer(double& slot) : slot_(slot) {}
  ~ScopedTimer() { slot_ += watch_.seconds(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& slot_;
  Stopwatch watch_;
};

}  // namespace lumiflow
