#include "harness/free_cores.h"

#include <sched.h>

#include <fstream>
#include <map>
#include <sstream>
#include <thread>

namespace lumiflow::harness {

namespace {

struct CpuTimes {
  unsigned long long idle = 0, total = 0;
};

// "cpuN user nice system idle iowait irq softirq steal ..." lines, by N.
std::map<int, CpuTimes> parse_proc_stat(const std::string& text) {
  std::map<int, CpuTimes> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("cpu", 0) != 0 || line.size() < 4 || line[3] < '0' || line[3] > '9') continue;
    std::istringstream in(line.substr(3));
    int cpu = -1;
    in >> cpu;
    CpuTimes t;
    unsigned long long v = 0;
    for (int field = 0; in >> v; ++field) {
      if (field == 3 || field == 4) t.idle += v;  // idle, iowait
      if (field < 8) t.total += v;               // guest time is already in user
    }
    if (cpu >= 0) out[cpu] = t;
  }
  return out;
}

std::string read_proc_stat() {
  std::ifstream in("/proc/stat");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<int> allowed_cpus() {
  std::vector<int> cpus;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  if (cpus.empty()) cpus.push_back(0);
  return cpus;
}

}  // namespace

int busy_cpus(const std::string& before_text, const std::string& after_text, const std::vector<int>& allowed) {
  const auto before = parse_proc_stat(before_text), after = parse_proc_stat(after_text);
  int busy = 0;
  for (int cpu : allowed) {
    const auto a = before.find(cpu), b = after.find(cpu);
    if (a == before.end() || b == after.end() || b->second.total <= a->second.total) continue;
    const double total = double(b->second.total - a->second.total);
    const double idle = double(b->second.idle - a->second.idle);
    busy += idle < 0.5 * total;
  }
  return busy;
}

CoreUse sample_core_use(std::chrono::milliseconds window) {
  CoreUse use;
  const std::vector<int> cpus = allowed_cpus();
  use.allowed = static_cast<int>(cpus.size());
  const std::string before = read_proc_stat();
  std::this_thread::sleep_for(window);
  use.busy = busy_cpus(before, read_proc_stat(), cpus);
  return use;
}

}  // namespace lumiflow::harness
