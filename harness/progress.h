// Progress of long runs on stderr: cases done/total, steps, elapsed time and ETA.
// Silent when stderr is not a terminal or when quiet; redraws at most ~10 times a second.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace lumiflow::harness {

class Progress {
 public:
  explicit Progress(bool enabled);
  static bool stderr_is_terminal();

  void start_case(int index, int total, const std::string& label);
  // Called by solvers from their main loop (thread-safe to call from one thread only).
  void steps(std::int64_t done, std::int64_t total);
  void end_case();
  bool enabled() const { return enabled_; }

 private:
  void draw(bool force);
  bool enabled_;
  int case_index_ = 0, case_total_ = 0;
  std::string label_;
  std::int64_t done_ = 0, total_ = 0;
  std::chrono::steady_clock::time_point case_start_, last_draw_;
};

}  // namespace lumiflow::harness
