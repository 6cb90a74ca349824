// Strict reading of numbers written as text (.scn and OBJ files, roulette_study's "rr"): a
// token is a number only when all of it is a decimal number, so "nan", "inf", "0x10",
// "1.5f", "abc" and "" are refused instead of reading as 0 (or as a prefix) the way
// `stream >> float` does. Values are correctly rounded, as strtof/strtod (and so NRenderer's
// stream reads) round them; a value that underflows becomes a zero of its sign, as there.
#pragma once
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

namespace lumiflow::render {

// [+-] (digits [. [digits]] | . digits) [(e|E) [+-] digits]
inline bool is_decimal_number(std::string_view t) {
  std::size_t i = 0;
  auto digits = [&] {
    const std::size_t start = i;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9') ++i;
    return i - start;
  };
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < t.size() && t[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == t.size();
}

namespace detail {
// from_chars does not take a leading '+'.
inline std::string_view without_plus(std::string_view t) { return !t.empty() && t[0] == '+' ? t.substr(1) : t; }
// Whether a decimal number that from_chars found out of range overflows (rather than
// underflows): strtod tells them apart by returning ±HUGE_VAL.
inline bool overflows_double(std::string_view t) { return std::isinf(std::strtod(std::string(t).c_str(), nullptr)); }
inline bool negative(std::string_view t) { return !t.empty() && t[0] == '-'; }
}  // namespace detail

// The number `t` in single precision; nullopt with `problem` ("not a number", "beyond single
// precision (±3.4e38)") otherwise.
inline std::optional<float> parse_float(std::string_view t, std::string& problem) {
  if (!is_decimal_number(t)) {
    problem = "not a decimal number";
    return std::nullopt;
  }
  const std::string_view s = detail::without_plus(t);
  float x = 0.0f;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    double wide = 0.0;
    const auto rd = std::from_chars(s.data(), s.data() + s.size(), wide, std::chars_format::general);
    const bool over = rd.ec == std::errc::result_out_of_range ? detail::overflows_double(s) : std::fabs(wide) > FLT_MAX;
    if (over) {
      problem = "beyond single precision (magnitude at most 3.4e38)";
      return std::nullopt;
    }
    return detail::negative(s) ? -0.0f : 0.0f;
  }
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    problem = "not a decimal number";
    return std::nullopt;
  }
  return x;
}

// The number `t` in double precision; nullopt with `problem` otherwise.
inline std::optional<double> parse_double(std::string_view t, std::string& problem) {
  if (!is_decimal_number(t)) {
    problem = "not a decimal number";
    return std::nullopt;
  }
  const std::string_view s = detail::without_plus(t);
  double x = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), x, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    if (detail::overflows_double(s)) {
      problem = "beyond double precision (magnitude at most 1.8e308)";
      return std::nullopt;
    }
    return detail::negative(s) ? -0.0 : 0.0;
  }
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) {
    problem = "not a decimal number";
    return std::nullopt;
  }
  return x;
}

// The integer `t` ([-]digits, no sign '+', no exponent); nullopt with `problem` otherwise.
inline std::optional<long long> parse_integer(std::string_view t, std::string& problem) {
  long long x = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  if (r.ec == std::errc::result_out_of_range) {
    problem = "an integer too large";
    return std::nullopt;
  }
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size()) {
    problem = "not an integer";
    return std::nullopt;
  }
  return x;
}

}  // namespace lumiflow::render
