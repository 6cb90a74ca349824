// Replays every saved fuzz reproducer (tests/fuzz/regressions/<target>/<file>) through the same
// oracle as lumiflow_fuzz: the loader returns or throws a std::exception naming the file; no
// crash, hang or std::bad_alloc. One test per file; files ending in .txt or .md are notes, and
// <file>.expect, when present, names the outcome the file must have ("rejected": an input that
// must be refused, such as a grid whose memory cannot be allocated).
#include <gtest/gtest.h>

#include <algorithm>

#include "app/register_solvers.h"
#include "fuzz_support.h"

namespace lumiflow::fuzz {
namespace {

struct Entry {
  Target target;
  fs::path file;
};

void PrintTo(const Entry& e, std::ostream* os) { *os << target_name(e.target) << "/" << e.file.filename().string(); }

fs::path regressions_dir() { return fs::path(LUMIFLOW_SOURCE_DIR) / "tests" / "fuzz" / "regressions"; }

std::vector<Entry> entries() {
  std::vector<Entry> out;
  for (Target t : kAllTargets) {
    const fs::path dir = regressions_dir() / target_name(t);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && ext != ".txt" && ext != ".md" && ext != ".expect") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (auto& f : files) out.push_back({t, f});
  }
  return out;
}

class FuzzRegression : public ::testing::TestWithParam<Entry> {
 protected:
  static void SetUpTestSuite() {
    registry_ = new harness::SolverRegistry(make_registry());
    workspace_ = new Workspace(LUMIFLOW_SOURCE_DIR);
  }
  static void TearDownTestSuite() {
    delete workspace_;
    delete registry_;
  }
  static harness::SolverRegistry* registry_;
  static Workspace* workspace_;
};
harness::SolverRegistry* FuzzRegression::registry_ = nullptr;
Workspace* FuzzRegression::workspace_ = nullptr;

TEST_P(FuzzRegression, LoaderReturnsOrRejectsNamingTheFile) {
  const Entry& e = GetParam();
  const Seed seed = regression_seed(e.target, e.file);
  const Outcome o = check_input(*workspace_, *registry_, seed, seed.text, Limits::from_env());
  EXPECT_FALSE(o.failed()) << target_name(e.target) << " " << e.file.string() << ": " << kind_name(o.kind) << ": "
                           << o.message;
  if (const std::string want = expected_outcome(e.file); !want.empty()) {
    EXPECT_EQ(kind_name(o.kind), want) << e.file.string() << ": " << o.message;
  }
}

std::string test_name(const ::testing::TestParamInfo<Entry>& info) {
  std::string name = target_name(info.param.target) + "_" + info.param.file.filename().string();
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Files, FuzzRegression, ::testing::ValuesIn(entries()), test_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(FuzzRegression);

// The seed corpus must load, or the mutants would only ever reach an early error.
TEST(FuzzCorpus, SeedsLoad) {
  const harness::SolverRegistry registry = make_registry();
  Workspace ws(LUMIFLOW_SOURCE_DIR);
  for (Target t : kAllTargets) {
    const auto seeds = ws.seeds(t);
    EXPECT_FALSE(seeds.empty()) << target_name(t);
    for (const Seed& s : seeds) {
      const Outcome o = check_input(ws, registry, s, s.text, Limits::from_env());
      EXPECT_EQ(o.kind, Outcome::Accepted) << target_name(t) << " " << s.label << ": " << kind_name(o.kind) << ": "
                                           << o.message;
    }
  }
}

// The driver is deterministic: the same (seed, target, index) gives the same bytes.
TEST(FuzzMutator, Deterministic) {
  Workspace ws(LUMIFLOW_SOURCE_DIR);
  for (Target t : kAllTargets) {
    const auto seeds = ws.seeds(t);
    for (std::uint64_t i = 0; i < 20; ++i) {
      std::size_t a = 0, b = 0;
      EXPECT_EQ(make_mutant(t, seeds, 7, i, a), make_mutant(t, seeds, 7, i, b)) << target_name(t) << " #" << i;
      EXPECT_EQ(a, b);
    }
  }
}

// The oracle itself: a crash, a hang, a bad_alloc and an unnamed error are all caught.
TEST(FuzzOracle, ClassifiesFailures) {
  Limits l;
  l.timeout_s = 1;
  EXPECT_EQ(run_isolated([] {}, {}, l).kind, Outcome::Accepted);
  EXPECT_EQ(run_isolated([] { throw std::runtime_error("/x/y.json: bad"); }, {"/x/y.json"}, l).kind, Outcome::Rejected);
  EXPECT_EQ(run_isolated([] { throw std::runtime_error("bad"); }, {"/x/y.json"}, l).kind, Outcome::NoFile);
  EXPECT_EQ(run_isolated([] { throw std::runtime_error(""); }, {"/x/y.json"}, l).kind, Outcome::EmptyMessage);
  EXPECT_EQ(run_isolated([] { throw std::bad_alloc(); }, {}, l).kind, Outcome::BadAlloc);
  EXPECT_EQ(run_isolated([] { throw 42; }, {}, l).kind, Outcome::NonStdException);
  EXPECT_EQ(run_isolated([] { std::abort(); }, {}, l).kind, Outcome::Crash);
#if !defined(__SANITIZE_ADDRESS__)
  // The child's address space is limited, so an allocation beyond it is a bad_alloc, not a swap storm.
  l.memory_mb = 1024;
  EXPECT_EQ(run_isolated([] { std::vector<char> v(std::size_t(3) << 30); }, {}, l).kind, Outcome::BadAlloc);
#endif
  EXPECT_EQ(run_isolated([] {
    for (;;) asm volatile("");
  }, {}, l).kind, Outcome::Hang);
}

}  // namespace
}  // namespace lumiflow::fuzz
