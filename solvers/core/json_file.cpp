#include "core/json_file.h"

#include <fmt/format.h>

#include "core/read_file.h"

namespace lumiflow {

namespace {

struct LineColumn {
  std::size_t line = 1, column = 1;
};

LineColumn line_column(const std::string& text, std::size_t offset) {
  LineColumn lc;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++lc.line;
      lc.column = 1;
    } else {
      ++lc.column;
    }
  }
  return lc;
}

// Offset of the first bracket that opens level kMaxJsonDepth + 1, or npos. Strings are
// skipped (with their escapes), so brackets inside them do not count.
std::size_t too_deep_at(const std::string& text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::string::npos;
}

}  // namespace

Json parse_json_text(const std::string& text, const std::filesystem::path& file) {
  if (const std::size_t at = too_deep_at(text); at != std::string::npos) {
    const LineColumn lc = line_column(text, at);
    throw ParamError("", fmt::format("invalid JSON at line {}, column {}: nested deeper than {} levels", lc.line,
                                     lc.column, kMaxJsonDepth),
                     file);
  }
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    const LineColumn lc = line_column(text, e.byte == 0 ? 0 : e.byte - 1);
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw ParamError("", fmt::format("invalid JSON at line {}, column {}: {}", lc.line, lc.column,
                                     pos == std::string::npos ? what : what.substr(pos)),
                     file);
  } catch (const Json::exception& e) {
    // Number overflow ("1e999") and the like: nlohmann gives no position for these.
    std::string what = e.what();
    const auto pos = what.find("] ");
    throw ParamError("", "invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos + 2)), file);
  }
}

Json load_json_file(const std::filesystem::path& file) {
  std::string text;
  try {
    text = read_file(file, kMaxJsonFileBytes);
  } catch (const FileReadError& e) {
    throw ParamError("", e.problem(), file);
  }
  return parse_json_text(text, file);
}

}  // namespace lumiflow
