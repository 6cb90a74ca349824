// SHA-256 (FIPS 180-4), for case ids and the spec file hashes recorded in manifests.
#pragma once
#include <string>
#include <string_view>

namespace lumiflow {

// Lower-case hexadecimal digest of the bytes.
std::string sha256_hex(std::string_view bytes);

}  // namespace lumiflow
