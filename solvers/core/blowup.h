// Numerical blow-up: a solver that detects NaN, runaway energy or particles leaving the
// domain throws this with the step and the phase, and the harness stops the case without
// marking it complete (nothing half-computed is written as a result).
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace lumiflow {

class BlowUpError : public std::runtime_error {
 public:
  BlowUpError(std::int64_t step, std::string phase, std::string cause)
      : std::runtime_error("numerical blow-up at step " + std::to_string(step) + " in phase '" + phase +
                           "': " + cause),
        step_(step), phase_(std::move(phase)), cause_(std::move(cause)) {}
  std::int64_t step() const { return step_; }
  const std::string& phase() const { return phase_; }
  const std::string& cause() const { return cause_; }

 private:
  std::int64_t step_;
  std::string phase_;
  std::string cause_;
};

}  // namespace lumiflow
