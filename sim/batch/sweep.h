#pragma once
// Sweep files: a base scene and the points to run it at, each point a set of key=value
// overrides validated like `--set`. See scenes/README.md ("Sweep files").

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace gearsim::sim {

struct SweepPoint {
  std::size_t index = 0;
  std::vector<std::pair<std::string, double>> values;  // axis key -> value, in axis order
  std::vector<std::string> overrides;                  // "key=value", as for --set
};

struct Sweep {
  std::string file;  // the sweep file
  std::string name;
  std::string base_scene;  // path of the base scene (relative to the sweep file's folder)
  std::vector<std::string> keys;
  std::vector<SweepPoint> points;
};

/// Longest axis (`values`, `linspace`/`logspace` count), and the points a sweep may have
/// (`max_points`: its default, some 15 min of 5 s servo runs on two cores, and the ceiling a
/// sweep may raise it to, which keeps the points' overrides in memory within a few hundred MB).
inline constexpr std::size_t kMaxAxisValues = 100000;
inline constexpr int kDefaultMaxPoints = 10000;
inline constexpr int kMaxPointsCeiling = 1000000;

/// Grid axes (`values`, `linspace`, `logspace`; `zip` groups vary together; the axes form the
/// Cartesian product, the first the slowest) and/or Monte Carlo samples (uniform, normal,
/// log-normal; plain random or Latin hypercube, seeded). Every key must be a scenario key the
/// base scene accepts: the first point is loaded to check, and an error names the sweep file,
/// the axis's line and the key. Throws ConfigError.
Sweep LoadSweep(const std::string& path);
Sweep LoadSweepText(const std::string& text, const std::string& file);

/// The inverse of the standard normal CDF, p in (0, 1), to full double precision.
double InverseNormalCdf(double p);

}  // namespace gearsim::sim
