// SHA-256 (FIPS 180-4), for case ids and the spec file hashes recorded in manifests.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace lumiflow {

// Incremental hashing, for files read in pieces.
class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes);
  std::string hex();  // lower-case hexadecimal digest; call once, after the last update

 private:
  std::array<std::uint32_t, 8> state_;
  std::array<unsigned char, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;
};

// Lower-case hexadecimal digest of the bytes.
std::string sha256_hex(std::string_view bytes);

// The digest of a file's content, read in 1 MiB pieces (an input mesh may be large).
std::string sha256_file(const std::filesystem::path& path);

}  // namespace lumiflow
