// Repeated timed runs of one case: every repetition must give the same bits, and each timing
// is summarised over the repetitions (median, min, max and every run), so that a figure can
// show the spread of a time measured on a shared machine.
//
// timings.json:
//   {"repeat": 5,
//    "load_average": {"before": [1, 5, 15 min], "after": [...]},
//    "timings": {"wall_s": {"median": ..., "min": ..., "max": ..., "runs": [...]},
//                "cpu_s": {...}, "<the solver's timing>": {...}}}
// wall_s and cpu_s are the harness's: the solver's run function, per repetition (the process's
// CPU time, all threads). Timings never enter metrics or goldens.
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>

#include "harness/solver.h"

namespace lumiflow::harness {

// "" when `a` and `b` hold the same bits in every metric, series, image (and its variance) and
// warning; else what differs first, e.g. "metric 'estimate': 0.33345 against 0.33351".
std::string first_difference(const CaseOutputs& a, const CaseOutputs& b);

// The 1, 5 and 15 minute load averages (zeros where the system does not say).
std::array<double, 3> load_average();

class TimingRuns {
 public:
  // One repetition: the solver's timings, and the harness's wall and CPU seconds.
  void add(const CaseOutputs& out, double wall_seconds, double cpu_seconds);
  // {"median", "min", "max", "runs"} of each timing.
  Json summary() const;
  // The whole timings.json document.
  Json document(int repeat, const std::array<double, 3>& load_before, const std::array<double, 3>& load_after) const;

 private:
  std::map<std::string, std::vector<double>> runs_;
};

// {"median", "min", "max", "runs"} of a list of times (the median of an even count: the mean
// of the two middle ones). `runs` must not be empty.
Json timing_statistics(const std::vector<double>& runs);

// The repetitions a stored timings.json was measured with (1 for the older flat form).
int stored_repeat(const Json& timings);

}  // namespace lumiflow::harness
