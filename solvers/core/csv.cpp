#include "core/csv.h"

#include <fmt/format.h>

#include <stdexcept>

namespace lumiflow {

void Series::add_row(std::vector<double> row) {
  if (row.size() != columns.size())
    throw std::invalid_argument(fmt::format("series row has {} values for {} columns", row.size(), columns.size()));
  rows.push_back(std::move(row));
}

std::string Series::to_csv() const {
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += '\n';
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) out += fmt::format("{}{:.17g}", i ? "," : "", row[i]);
    out += '\n';
  }
  return out;
}

}  // namespace lumiflow
