#include "harness/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace lumiflow {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFile, ReplacesContentAndLeavesNoTemporaries) {
  const fs::path dir = fs::temp_directory_path() / "lumiflow_atomic_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_file_atomic(dir / "a.txt", "first");
  write_file_atomic(dir / "a.txt", "second");
  EXPECT_EQ(read_file(dir / "a.txt"), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  EXPECT_THROW(write_file_atomic(dir / "missing-dir" / "b.txt", "x"), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lumiflow
