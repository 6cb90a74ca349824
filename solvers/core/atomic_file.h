// Crash-safe file output: content goes to a temporary file in the same directory, is
// flushed to disk, and is then renamed over the target, so a reader sees either the old
// file or the complete new one, never a half-written file.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace lumiflow {

// Throws std::runtime_error naming the path on failure; the target is left untouched.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Reads a whole regular file. Throws std::runtime_error naming the path when it is missing,
// is not a regular file (a directory, FIFO or device: /dev/zero would never end), or is
// larger than `max_bytes` (checked before anything is read).
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = std::uintmax_t(1) << 32);

// Why `path` cannot be read as a regular file ("does not exist", "is a directory", ...), or
// "" when it can.
std::string regular_file_problem(const std::filesystem::path& path);

}  // namespace lumiflow
