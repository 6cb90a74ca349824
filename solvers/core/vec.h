// Fixed-size vectors for geometry and fields, dimension-generic: Vec<2>, Vec<3>, ...
//
// Plain aggregates with value semantics; every operation is written out per component so
// that the compiler sees straight-line code for N = 2 and N = 3.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <ostream>

namespace lumiflow {

template <int N, class T = double>
struct Vec {
  static_assert(N >= 1, "a vector has at least one component");
  std::array<T, N> v{};

  constexpr Vec() = default;
  constexpr explicit Vec(T s) { v.fill(s); }
  template <class... Ts>
    requires(sizeof...(Ts) == N && N > 1)
  constexpr Vec(Ts... xs) : v{static_cast<T>(xs)...} {}

  constexpr T& operator[](int i) { return v[static_cast<std::size_t>(i)]; }
  constexpr const T& operator[](int i) const { return v[static_cast<std::size_t>(i)]; }
  constexpr T x() const { return v[0]; }
  constexpr T y() const requires(N >= 2) { return v[1]; }
  constexpr T z() const requires(N >= 3) { return v[2]; }

  constexpr Vec& operator+=(const Vec& o) { for (int i = 0; i < N; ++i) v[i] += o.v[i]; return *this; }
  constexpr Vec& operator-=(const Vec& o) { for (int i = 0; i < N; ++i) v[i] -= o.v[i]; return *this; }
  constexpr Vec& operator*=(const Vec& o) { for (int i = 0; i < N; ++i) v[i] *= o.v[i]; return *this; }
  constexpr Vec& operator*=(T s) { for (int i = 0; i < N; ++i) v[i] *= s; return *this; }
  constexpr Vec& operator/=(T s) { for (int i = 0; i < N; ++i) v[i] /= s; return *this; }
  friend constexpr Vec operator+(Vec a, const Vec& b) { return a += b; }
  friend constexpr Vec operator-(Vec a, const Vec& b) { return a -= b; }
  friend constexpr Vec operator*(Vec a, const Vec& b) { return a *= b; }
  friend constexpr Vec operator*(Vec a, T s) { return a *= s; }
  friend constexpr Vec operator*(T s, Vec a) { return a *= s; }
  friend constexpr Vec operator/(Vec a, T s) { return a /= s; }
  friend constexpr Vec operator-(Vec a) { for (int i = 0; i < N; ++i) a.v[i] = -a.v[i]; return a; }
  friend constexpr bool operator==(const Vec&, const Vec&) = default;
  friend std::ostream& operator<<(std::ostream& os, const Vec& a) {
    os << '(';
    for (int i = 0; i < N; ++i) os << (i ? ", " : "") << a.v[i];
    return os << ')';
  }
};

template <int N, class T> constexpr T dot(const Vec<N, T>& a, const Vec<N, T>& b) {
  T s = 0;
  for (int i = 0; i < N; ++i) s += a[i] * b[i];
  return s;
}
template <int N, class T> constexpr T length_squared(const Vec<N, T>& a) { return dot(a, a); }
template <int N, class T> T length(const Vec<N, T>& a) { return std::sqrt(dot(a, a)); }
template <int N, class T> Vec<N, T> normalize(const Vec<N, T>& a) { return a / length(a); }
template <class T> constexpr Vec<3, T> cross(const Vec<3, T>& a, const Vec<3, T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <int N, class T> constexpr Vec<N, T> min(const Vec<N, T>& a, const Vec<N, T>& b) {
  Vec<N, T> r;
  for (int i = 0; i < N; ++i) r[i] = a[i] < b[i] ? a[i] : b[i];
  return r;
}
template <int N, class T> constexpr Vec<N, T> max(const Vec<N, T>& a, const Vec<N, T>& b) {
  Vec<N, T> r;
  for (int i = 0; i < N; ++i) r[i] = a[i] > b[i] ? a[i] : b[i];
  return r;
}
template <int N, class T> constexpr T max_component(const Vec<N, T>& a) {
  T m = a[0];
  for (int i = 1; i < N; ++i) m = a[i] > m ? a[i] : m;
  return m;
}
template <int N, class T> bool all_finite(const Vec<N, T>& a) {
  for (int i = 0; i < N; ++i)
    if (!std::isfinite(a[i])) return false;
  return true;
}

using Vec2 = Vec<2, double>;
using Vec3 = Vec<3, double>;
using Vec2f = Vec<2, float>;
using Vec3f = Vec<3, float>;
using Vec2i = Vec<2, int>;
using Vec3i = Vec<3, int>;

}  // namespace lumiflow
