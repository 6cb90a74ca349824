// Parameter documentation recorded from the code that reads the parameters.
//
// The file that reads a parameter struct holds a table of its keys, each with a unit and a
// one-line description (ParamDoc), and its read() registers the table
// (ParamReader::document). A documenting reader (ParamReader::for_documentation) walks every
// read() over an empty object, so each key keeps its default: every get records the key's
// type, default, bounds or choices and every check the condition it expects, and the table
// adds the unit and the text. `lumiflow list --solvers --params` prints the result and
// docs/parameters.md is generated from it. A key read without a table entry, or an entry
// that no read reaches, is a problem the listing reports (and a test fails on), so a table
// cannot drift from the code it documents.
#pragma once
#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lumiflow {

struct ParamDoc {
  std::string_view key;   // relative to the reader that registers the table: "spacing", "blocks[].lo"
  std::string_view unit;  // "m", "s", "Pa", "" for a count or a name
  std::string_view text;  // one line: what it is, where it comes from
};

// One key as the listing shows it.
struct DocumentedParam {
  std::string key;            // from the solver's parameter root: "spacing", "camera.fov_deg", "blocks[].lo"
  std::string type;           // "number", "integer", "bool", "string", "file", "choice", "3 numbers", "list of numbers"
  std::string default_value;  // as JSON; empty when the key is required or has no value by default
  std::vector<std::string> constraints;  // "[1, 65536]", "one of \"a\", \"b\"", a check's expectation
  bool required = false;
  std::string unit;
  std::string text;
};

class ParamDocRecorder {
 public:
  // `pointer` is the key's JSON pointer (children of a list are read at "<list>/*").
  void record(const std::string& pointer, std::string type, std::string default_value);
  void add_constraint(const std::string& pointer, std::string constraint);
  void mark_required(const std::string& pointer);
  // Registers `table` for the keys of the reader at `pointer`.
  void add_table(const std::string& pointer, std::span<const ParamDoc> table);

  // The keys in the order they were first read, each with its table entry.
  std::vector<DocumentedParam> params() const;
  // "key \"x\" is read but not documented", "documented key \"y\" is never read".
  std::vector<std::string> problems() const;

  // "/camera/fov_deg" → "camera.fov_deg", "/blocks/*/lo" → "blocks[].lo".
  static std::string display_key(const std::string& pointer);

 private:
  DocumentedParam* find(const std::string& key);
  const ParamDoc* entry_for(const std::string& key) const;

  std::vector<DocumentedParam> params_;
  std::map<std::string, std::size_t> index_;
  std::vector<std::pair<std::string, std::span<const ParamDoc>>> tables_;  // (display prefix, table)
};

}  // namespace lumiflow
