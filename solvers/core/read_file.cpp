#include "core/read_file.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace lumiflow {

namespace fs = std::filesystem;

std::string regular_file_problem(const fs::path& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return "does not exist";
  if (fs::is_directory(st)) return "is a directory";
  if (!fs::is_regular_file(st)) return "is not a regular file (a FIFO, device or socket)";
  return "";
}

std::string read_file(const fs::path& path, std::uintmax_t max_bytes) {
  if (const std::string problem = regular_file_problem(path); !problem.empty())
    throw FileReadError(path, "cannot read: " + problem);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw FileReadError(path, "cannot read its size (" + ec.message() + ")");
  if (size > max_bytes)
    throw FileReadError(path, std::to_string(size) + " bytes, over the limit of " +
                             std::to_string(max_bytes) + " for this kind of file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileReadError(path, std::string("cannot open (") + std::strerror(errno) + ")");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size))
    throw FileReadError(path, "changed size while being read");
  return text;
}

}  // namespace lumiflow
