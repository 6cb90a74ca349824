// Column tables written as CSV: the series an experiment records (one row per step or per
// sample). Values are printed with 17 significant digits, so the CSV round-trips doubles.
#pragma once
#include <string>
#include <vector>

namespace lumiflow {

struct Series {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  explicit Series(std::vector<std::string> cols = {}) : columns(std::move(cols)) {}
  // Throws std::invalid_argument when the row length differs from the column count.
  void add_row(std::vector<double> row);
  std::string to_csv() const;
};

}  // namespace lumiflow
