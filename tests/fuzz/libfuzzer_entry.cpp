// Optional libFuzzer entry point (-DLUMIFLOW_LIBFUZZER=ON with clang; see README.md): one
// executable per target (LUMIFLOW_FUZZ_TARGET is its name), calling the same loader as
// lumiflow_fuzz in-process. Start it with the target's seed corpus, e.g.
//   build/tests/fuzz/lumiflow_libfuzzer_scn experiments/scenes/render/*.scn
// (libFuzzer treats file arguments as inputs and directories as corpora). An exception that
// is not a std::exception naming the file, a std::bad_alloc, a crash or a timeout (-timeout=N)
// is a finding.
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <new>
#include <string>

#include "app/register_solvers.h"
#include "fuzz_support.h"

using namespace lumiflow;
using namespace lumiflow::fuzz;

namespace {

struct State {
  harness::SolverRegistry registry = make_registry();
  Workspace ws{LUMIFLOW_SOURCE_DIR};
  Seed seed;
};

State& state() {
  static State* s = [] {
    auto* st = new State;
    const Target t = *target_from_name(LUMIFLOW_FUZZ_TARGET);
    const auto seeds = st->ws.seeds(t);
    if (seeds.empty()) {
      std::cerr << "no seeds for " << LUMIFLOW_FUZZ_TARGET << "\n";
      std::abort();
    }
    st->seed = seeds.front();  // where the input is written (and, for scenes, which spec loads it)
    return st;
  }();
  return *s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  State& st = state();
  const std::string text(reinterpret_cast<const char*>(data), size);
  const fs::path written = write_input(st.ws, st.seed, text);
  try {
    call_loader(st.ws, st.registry, st.seed, written);
  } catch (const std::bad_alloc&) {
    std::cerr << "std::bad_alloc escaped the loader\n";
    std::abort();
  } catch (const std::exception& e) {
    const std::string m = e.what();
    bool named = false;
    for (const auto& n : names_for(st.ws, st.seed, written)) named = named || m.find(n) != std::string::npos;
    if (m.empty() || !named) {
      std::cerr << "error message without the file: \"" << m << "\"\n";
      std::abort();
    }
  }
  return 0;
}
