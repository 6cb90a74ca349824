// Reading a JSON file that a user wrote (a spec, a scene): bounded in size and nesting, with
// every error naming the file and the line and column.
//
// Limits: a JSON file is at most 64 MiB and nests at most 64 arrays/objects deep. Deeper
// nesting is refused before parsing, because later recursive passes (schema validation,
// printing) would overflow the stack on input such as 100,000 nested brackets.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

#include "core/param_reader.h"

namespace lumiflow {

inline constexpr std::size_t kMaxJsonFileBytes = std::size_t(64) << 20;
inline constexpr int kMaxJsonDepth = 64;

// Parses `text` (the content of `file`); throws ParamError(file set, pointer "") with the line
// and column of a syntax error, an out-of-range number ("1e999") or too deep a nesting.
Json parse_json_text(const std::string& text, const std::filesystem::path& file);

// Reads and parses `file`; throws ParamError naming it (missing, not a regular file, too large).
Json load_json_file(const std::filesystem::path& file);

}  // namespace lumiflow
