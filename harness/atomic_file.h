// Crash-safe file output: content goes to a temporary file in the same directory, is
// flushed to disk, and is then renamed over the target, so a reader sees either the old
// file or the complete new one, never a half-written file.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/read_file.h"  // the harness reads what it writes

namespace lumiflow {

// Throws std::runtime_error naming the path on failure; the target is left untouched.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

}  // namespace lumiflow
