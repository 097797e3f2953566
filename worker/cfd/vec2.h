// Vec2: a 2D vector of doubles, the type of positions, normals and velocities in the public API.
#pragma once
#include <cmath>

namespace fishrl::cfd {

struct Vec2 {
  double x = 0, y = 0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline Vec2 operator*(Vec2 a, double s) { return {s * a.x, s * a.y}; }
inline Vec2& operator+=(Vec2& a, Vec2 b) {
  a.x += b.x;
  a.y += b.y;
  return a;
}
inline Vec2& operator-=(Vec2& a, Vec2 b) {
  a.x -= b.x;
  a.y -= b.y;
  return a;
}
/// dot(a, b) = a·b
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// cross(a, b) = a_x b_y − a_y b_x, the z-component of a × b (counter-clockwise positive).
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
/// norm(a) = |a| (not std::hypot: several times the cost in the body measurement, and the lengths here cannot
/// overflow)
inline double norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }
/// rotate(a, θ) = R(θ) a, counter-clockwise by θ radians.
inline Vec2 rotate(Vec2 a, double c, double s) { return {c * a.x - s * a.y, s * a.x + c * a.y}; }
inline Vec2 rotate(Vec2 a, double theta) { return rotate(a, std::cos(theta), std::sin(theta)); }
/// perp(a) = ẑ × a = (−a_y, a_x); the velocity of a point at r from the axis is ω perp(r).
inline Vec2 perp(Vec2 a) { return {-a.y, a.x}; }

}  // namespace fishrl::cfd
