// Reading a whole file that a user named, with a clear error when it is not a regular file or
// is too large (checked before anything is read).
#pragma once
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace lumiflow {

// Why a file could not be read: what() is "<path>: <problem>", problem() the part after the
// path, for callers that name the file their own way.
class FileReadError : public std::runtime_error {
 public:
  FileReadError(const std::filesystem::path& path, const std::string& problem)
      : std::runtime_error(path.string() + ": " + problem), problem_(problem) {}
  const std::string& problem() const { return problem_; }

 private:
  std::string problem_;
};

// Reads a whole regular file. Throws FileReadError naming the path when it is missing,
// is not a regular file (a directory, FIFO or device: /dev/zero would never end), or is
// larger than `max_bytes` (checked before anything is read).
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = std::uintmax_t(1) << 32);

// Why `path` cannot be read as a regular file ("does not exist", "is a directory", ...), or
// "" when it can.
std::string regular_file_problem(const std::filesystem::path& path);

}  // namespace lumiflow
