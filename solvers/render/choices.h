// One table per choice of a string parameter: each row is a name (what the JSON says), a
// one-line description and what the name selects. Parsing, the error's list of choices and
// dispatch all read the same rows, so adding a choice is adding a row.
#pragma once
#include <ranges>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lumiflow::render {

// The plain row: a name that selects a value.
template <class Value>
struct Choice {
  std::string_view name;
  std::string_view description;
  Value value;
};

// The (name, value) pairs of a table, as ParamReader::get_enum takes them (its error lists
// the names in the table's order). A row type needs `name` and `value`.
template <class Table>
auto choice_names(const Table& table) {
  using Row = std::ranges::range_value_t<Table>;
  std::vector<std::pair<std::string, decltype(Row::value)>> names;
  for (const Row& row : table) names.emplace_back(std::string(row.name), row.value);
  return names;
}

// The row that selects `value`. Every value of an enum has its row, so a miss is a table
// that lost one: a programming error, not a parameter error.
template <class Table, class Value>
const auto& choice_of(const Table& table, const Value& value) {
  for (const auto& row : table)
    if (row.value == value) return row;
  throw std::logic_error("a choice table has no row for one of its values");
}

}  // namespace lumiflow::render
