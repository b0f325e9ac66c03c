#include "sim/batch/sweep.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <random>

#include "sim/core/errors.h"
#include "sim/core/files.h"
#include "sim/core/text.h"
#include "sim/core/units.h"
#include "sim/scenario/scenario_loader.h"
#include "sim/scenario/yaml_document.h"
#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {
namespace {

// One varied key and its values (a zip group is several of these of equal length).
struct Axis {
  std::string key;
  std::string location;  // file:line:col of the axis, for errors about the key
  std::vector<double> values;
};

std::vector<double> Spaced(YamlMap map, bool logarithmic) {
  const double start = map.Number("start", std::nullopt), stop = map.Number("stop", std::nullopt);
  const int count = map.Integer("count", std::nullopt);
  map.Require(count >= 1 && count <= static_cast<int>(kMaxAxisValues), "count",
              fmt::format("in [1, {}]", kMaxAxisValues), count);
  if (logarithmic) {
    map.Require(start > 0.0, "start", "> 0 for a logspace", start);
    map.Require(stop > 0.0, "stop", "> 0 for a logspace", stop);
  }
  map.Finish();
  std::vector<double> v;
  for (int i = 0; i < count; ++i) {
    // The last value is `stop` exactly, not start plus accumulated steps.
    const double f = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
    v.push_back(i == count - 1 && count > 1 ? stop
                                            : (logarithmic ? start * std::pow(stop / start, f)
                                                           : start + f * (stop - start)));
  }
  return v;
}

Axis ReadAxis(YamlMap& map) {
  Axis axis;
  axis.key = map.Text("key", std::nullopt);
  axis.location = map.LocationOf("key");
  const int forms = map.Has("values") + map.Has("linspace") + map.Has("logspace");
  if (forms != 1) map.Fail("values", "give one of values, linspace or logspace");
  if (map.Has("values")) axis.values = map.NumberList("values", false, kMaxAxisValues);
  if (map.Has("linspace")) axis.values = Spaced(map.Map("linspace"), false);
  if (map.Has("logspace")) axis.values = Spaced(map.Map("logspace"), true);
  if (axis.values.empty()) map.Fail("values", "expected at least one value");
  map.Finish();
  return axis;
}

// A grid axis: one key, or a zip group whose keys move together.
std::vector<Axis> ReadGridAxis(YamlMap& map) {
  if (!map.Has("zip")) return {ReadAxis(map)};
  std::vector<Axis> group;
  for (YamlMap& item : map.MapList("zip")) group.push_back(ReadAxis(item));
  if (group.empty()) map.Fail("zip", "expected a list of axes");
  for (const Axis& a : group) {
    if (a.values.size() != group[0].values.size()) {
      map.Fail("zip", fmt::format("zipped axes need equal lengths: {} has {}, {} has {}",
                                  group[0].key, group[0].values.size(), a.key, a.values.size()));
    }
  }
  map.Finish();
  return group;
}

// Uniform in (0, 1) from 53 random bits: the same numbers on every platform (mt19937_64 is
// specified bit for bit; the standard's distributions are not).
double Unit(std::mt19937_64& rng) { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; }

struct Distribution {
  enum class Kind { kUniform, kNormal, kLogNormal } kind = Kind::kUniform;
  double a = 0.0, b = 1.0;  // low/high, mean/std, mu/sigma (of the logarithm)
  double At(double u) const {
    switch (kind) {
      case Kind::kUniform:
        return a + u * (b - a);
      case Kind::kNormal:
        return a + b * InverseNormalCdf(u);
      case Kind::kLogNormal:
        return std::exp(a + b * InverseNormalCdf(u));
    }
    return 0.0;
  }
};

std::vector<Axis> ReadMonteCarlo(YamlMap map) {
  const int samples = map.Integer("samples", std::nullopt);
  map.Require(samples >= 1 && samples <= 1000000, "samples", "in [1, 1000000]", samples);
  const auto seed = static_cast<std::uint64_t>(map.Integer("seed", 1, Closed(0, kMaxSeed)));
  const bool latin =
      map.Choice("method", {"random", "latin_hypercube"}, "random") == "latin_hypercube";
  std::mt19937_64 rng(seed);
  std::vector<Axis> axes;
  for (YamlMap& p : map.MapList("parameters")) {
    Axis axis;
    axis.key = p.Text("key", std::nullopt);
    axis.location = p.LocationOf("key");
    Distribution d;
    const std::string kind =
        p.Choice("distribution", {"uniform", "normal", "log_normal"}, std::nullopt);
    if (kind == "uniform") {
      d.a = p.Number("low", std::nullopt);
      d.b = p.Number("high", std::nullopt);
      p.Require(d.b > d.a, "high", fmt::format("> low = {}", d.a), d.b);
    } else {
      d.kind = kind == "normal" ? Distribution::Kind::kNormal : Distribution::Kind::kLogNormal;
      const char* centre = kind == "normal" ? "mean" : "mu";
      const char* spread = kind == "normal" ? "std" : "sigma";
      d.a = p.Number(centre, std::nullopt);
      d.b = p.Number(spread, std::nullopt);
      p.Require(d.b > 0.0, spread, "> 0", d.b);
    }
    p.Finish();
    // Latin hypercube: one sample in each of the n equal-probability strata, strata shuffled
    // per parameter (Fisher-Yates on the same generator).
    std::vector<std::size_t> strata(static_cast<std::size_t>(samples));
    std::iota(strata.begin(), strata.end(), 0);
    if (latin) {
      for (std::size_t i = strata.size(); i > 1; --i) {
        std::swap(strata[i - 1], strata[static_cast<std::size_t>(Unit(rng) * i)]);
      }
    }
    for (int i = 0; i < samples; ++i) {
      const double u = latin ? (strata[i] + Unit(rng)) / samples : Unit(rng);
      axis.values.push_back(d.At(u));
    }
    axes.push_back(std::move(axis));
  }
  if (axes.empty()) map.Fail("parameters", "expected a list of {key, distribution, ...}");
  map.Finish();
  return axes;
}

std::string ReadText(const std::string& path) {
  try {
    return ReadInputFile(path);
  } catch (const InputFileError& e) {
    throw ConfigError(path, "(file)", std::string("the sweep file ") + e.what());
  }
}

}  // namespace

double InverseNormalCdf(double p) {
  // Acklam's rational approximation (relative error 1.15e-9), then one Halley step on
  // Phi(x) - p with Phi from erfc: full double precision.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p > 1.0 - 0.02425) {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * kPi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

namespace {

// The points: every key once (zip keys move together), the Cartesian product of the groups with
// the first varying slowest.
void BuildPoints(const std::vector<std::vector<Axis>>& grid, Sweep& sweep) {
  std::size_t total = 1;
  std::map<std::string, std::string> axis_at;  // key -> the location of its axis
  for (const auto& group : grid) {
    for (const Axis& a : group) {
      const auto [first, fresh] = axis_at.emplace(a.key, a.location);
      if (!fresh) {
        throw ConfigError(a.location, a.key,
                          fmt::format("varied by two axes (the first at {}); a key may have one "
                                      "axis (zip keys that move together)",
                                      first->second));
      }
      sweep.keys.push_back(a.key);
    }
    total *= group[0].values.size();
  }
  for (std::size_t index = 0; index < total; ++index) {
    SweepPoint point;
    point.index = index;
    std::size_t rest = index, stride = total;
    for (const auto& group : grid) {
      stride /= group[0].values.size();
      const std::size_t i = rest / stride;
      rest %= stride;
      for (const Axis& a : group) {
        point.values.emplace_back(a.key, a.values[i]);
        point.overrides.push_back(fmt::format("{}={}", a.key, a.values[i]));
      }
    }
    sweep.points.push_back(std::move(point));
  }
}

// Every key must exist in the scenario: load the first point, and put the blame on the axis.
void RequireKeysOfTheScene(const std::vector<std::vector<Axis>>& grid, const Sweep& sweep,
                           const std::string& base_location) {
  try {
    LoadScenario(sweep.base_scene, sweep.points.front().overrides);
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    for (const auto& group : grid) {
      for (const Axis& a : group) {
        if (message.rfind("--set " + a.key + "=", 0) == 0) {
          throw ConfigError(
              a.location, a.key,
              "not accepted by the base scene: " + message.substr(message.find(": ") + 2));
        }
      }
    }
    throw ConfigError(base_location, "base", "the base scene does not load: " + message);
  }
}

}  // namespace

Sweep LoadSweepText(const std::string& text, const std::string& file) {
  const YAML::Node root = ParseYamlDocument(text, {file, true});
  if (!root.IsMap()) {
    const YAML::Mark mark = root.Mark();
    throw ConfigError(mark.is_null()
                          ? file + ":1:1"
                          : fmt::format("{}:{}:{}", file, mark.line + 1, mark.column + 1),
                      "(top level)", "expected a mapping with base and axes (or monte_carlo)");
  }
  YamlSource source;
  source.Attribute("", {file, true});
  YamlMap top(root, "", source);
  Sweep sweep;
  sweep.file = file;
  sweep.name = top.Text("name", "");
  const std::string base = top.Text("base", std::nullopt);
  const std::string base_location = top.LocationOf("base");
  sweep.base_scene = (std::filesystem::path(file).parent_path() / base).lexically_normal().string();
  RequireText(sweep.base_scene, "base");
  // The grid: axes in order, each a key or a zip group.
  std::vector<std::vector<Axis>> grid;
  for (YamlMap& axis : top.MapList("axes")) grid.push_back(ReadGridAxis(axis));
  if (top.Has("monte_carlo")) grid.push_back(ReadMonteCarlo(top.Map("monte_carlo")));
  if (grid.empty()) top.Fail("axes", "missing; expected axes and/or monte_carlo");
  const int max_points = top.Integer("max_points", kDefaultMaxPoints,
                                     Closed(1.0, static_cast<double>(kMaxPointsCeiling)));
  top.Finish();
  // The size first, from the axes' lengths: a product too large is refused before any point is
  // built.
  double total_points = 1.0;
  std::string product;
  for (const auto& group : grid) {
    total_points *= static_cast<double>(group[0].values.size());
    product += fmt::format("{}{}", product.empty() ? "" : " x ", group[0].values.size());
  }
  if (total_points > max_points) {
    top.Fail(top.Has("max_points") ? "max_points" : "axes",
             fmt::format("the sweep would have {:.6g} points ({}); the limit is max_points = {} "
                         "(raise it up to {})",
                         total_points, product, max_points, kMaxPointsCeiling));
  }
  BuildPoints(grid, sweep);
  RequireKeysOfTheScene(grid, sweep, base_location);
  return sweep;
}

Sweep LoadSweep(const std::string& path) {
  RequireText(path, "(sweep file name)");
  return LoadSweepText(ReadText(path), path);
}

}  // namespace gearsim::sim
