// The default thread count: the cores this process may use that no other process keeps busy.
//
// Solvers split their loops statically and meet at a barrier many times per step, so a thread
// that shares its core with a busy process holds every barrier for a scheduler time slice:
// one 200² smoke case took 24 s on two threads against 1.4 s on one while another process kept
// a core busy. `--threads 0` (the default) therefore samples the CPUs' use for a moment
// before the run and leaves out those that are busy. An explicit --threads N is used as given.
#pragma once
#include <chrono>
#include <string>
#include <vector>

namespace lumiflow::harness {

struct CoreUse {
  int allowed = 1;  // CPUs in this process's affinity mask
  int busy = 0;     // of those, how many other processes kept more than half busy
  int free() const { return allowed - busy > 1 ? allowed - busy : 1; }
};

// Busy CPUs between two samples of /proc/stat, among `allowed` CPU numbers. A CPU is busy
// when less than half of its time between the samples was idle.
int busy_cpus(const std::string& proc_stat_before, const std::string& proc_stat_after, const std::vector<int>& allowed);

// Samples /proc/stat over `window` (this process is idle meanwhile).
CoreUse sample_core_use(std::chrono::milliseconds window = std::chrono::milliseconds(100));

}  // namespace lumiflow::harness
