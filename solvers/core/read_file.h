// Reading a whole file that a user named, with a clear error when it is not a regular file or
// is too large (checked before anything is read).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace lumiflow {

// Reads a whole regular file. Throws std::runtime_error naming the path when it is missing,
// is not a regular file (a directory, FIFO or device: /dev/zero would never end), or is
// larger than `max_bytes` (checked before anything is read).
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = std::uintmax_t(1) << 32);

// Why `path` cannot be read as a regular file ("does not exist", "is a directory", ...), or
// "" when it can.
std::string regular_file_problem(const std::filesystem::path& path);

}  // namespace lumiflow
