#pragma once
// Unit conversions for the edges of the program (scenario files, reports). Inside, everything is
// SI.

#include <numbers>

namespace gearsim {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInfinity = __builtin_huge_val();

constexpr double DegToRad(double degrees) { return degrees * (kPi / 180.0); }
constexpr double RadToDeg(double radians) { return radians * (180.0 / kPi); }
constexpr double RpmToRadPerS(double rpm) { return rpm * (2.0 * kPi / 60.0); }
constexpr double MmToM(double millimetres) { return millimetres * 1e-3; }
constexpr double MToMm(double metres) { return metres * 1e3; }

}  // namespace gearsim
