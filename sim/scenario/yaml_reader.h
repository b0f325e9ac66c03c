#pragma once
// Strict reading of one YAML mapping: every key read is ticked off, Finish() rejects the rest,
// and every error carries file:line:col and the dotted key path.

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gearsim::sim {

/// Where a part of the scenario tree came from: a file (then nodes carry line and column) or a
/// command-line override.
struct YamlOrigin {
  std::string label;  // "scenes/x.yaml" or "--set key=value"
  bool has_lines = true;
};

/// Where the tree came from. A node's origin is that of the longest prefix of its dotted path in
/// `origins` ("" is the top-level file): a scene that extends another, or a --set, replaces whole
/// subtrees, and each keeps the place it was written.
struct YamlSource {
  std::map<std::string, YamlOrigin> origins;
  /// When set, every key path the loader asks for is added (list indices written as []): the
  /// complete schema, which tests compare with scenes/README.md.
  std::set<std::string>* queried_keys = nullptr;

  const YamlOrigin& OriginOf(std::string path) const;
  /// Records that `path` and everything below it now comes from `origin`.
  void Attribute(const std::string& path, YamlOrigin origin);
};

/// A key path with its list indices left out, as the schema lists it:
/// "reference.steps[3].time_s" -> "reference.steps[].time_s".
std::string WithoutIndices(std::string_view path);

/// The interval a value must lie in: what a real bench can have (scenes/README.md gives each
/// key's).
struct Bounds {
  double low, high;
  bool low_open = false, high_open = false;
  bool Contains(double value) const;
  std::string Text() const;            // "(0, 1000]"
  Bounds Scaled(double factor) const;  // the same interval in another unit (factor > 0)
};
/// Noise and sampling seeds are integers in [0, kMaxSeed].
inline constexpr double kMaxSeed = 2147483647.0;

/// Shorthands: [low, high], (low, high], [low, high).
inline Bounds Closed(double low, double high) { return {low, high}; }
inline Bounds AboveUpTo(double low, double high) { return {low, high, true, false}; }
inline Bounds FromBelow(double low, double high) { return {low, high, false, true}; }

class YamlMap {
 public:
  /// Throws ConfigError unless `node` is a mapping.
  /// `parent` gives the location to report when `node` is absent.
  YamlMap(const YAML::Node& node, std::string path, const YamlSource& source,
          const YAML::Node& parent = YAML::Node());

  bool Has(const std::string& key) const;
  /// The key as this map gives it: `key` (an SI name such as floor_gap_m), or its edge-unit
  /// variant (floor_gap_mm, backlash_deg) when only that is here; so a check on the SI value
  /// points at the line the user wrote.
  std::string GivenAs(const std::string& key) const;
  bool IsList(const std::string& key) const { return Has(key) && node_[key].IsSequence(); }
  /// A number; `fallback` empty means the key is required.
  double Number(const std::string& key, std::optional<double> fallback);
  int Integer(const std::string& key, std::optional<int> fallback);
  /// The same, refused with "must be in [a, b], got x" outside `bounds` (a default is not checked).
  double Number(const std::string& key, std::optional<double> fallback, const Bounds& bounds);
  int Integer(const std::string& key, std::optional<int> fallback, const Bounds& bounds);
  std::string Text(const std::string& key, std::optional<std::string> fallback);
  /// One of `choices`; the error lists them.
  std::string Choice(const std::string& key, const std::vector<std::string>& choices,
                     std::optional<std::string> fallback);
  /// An angle given as `<base>_deg` or `<base>_rad` (not both); returned in rad. `deg_bounds`, in
  /// degrees, is checked in the unit the key was given in.
  std::optional<double> Angle(const std::string& base,
                              std::optional<Bounds> deg_bounds = std::nullopt);
  /// A length given as `<base>_mm` or `<base>_m`; returned in m. `mm_bounds` as for Angle.
  std::optional<double> Length(const std::string& base,
                               std::optional<Bounds> mm_bounds = std::nullopt);
  /// A modulus of elasticity given as `<base>_GPa` or `<base>_Pa`; returned in Pa.
  std::optional<double> Modulus(const std::string& base,
                                std::optional<Bounds> gpa_bounds = std::nullopt);
  /// Lists of numbers (coefficients, gains, poles, points) are at most this long.
  static constexpr std::size_t kMaxListLength = 64;
  /// A list of at most max_length numbers, e.g. `[1, 2.5, 3]`; absent gives {} when
  /// `optional`, else an error.
  std::vector<double> NumberList(const std::string& key, bool optional,
                                 std::size_t max_length = kMaxListLength);
  /// A child mapping; an absent key gives an empty map at this map's location, a null one (`key:`
  /// with no value) is refused.
  YamlMap Map(const std::string& key);
  /// A child sequence of mappings.
  std::vector<YamlMap> MapList(const std::string& key);

  /// The key's static range from the schema (schema.h): the one home of every range that does not
  /// depend on other keys. For a pair (`module_mm`/`module_m`) give the base, `module`.
  Bounds Range(const std::string& key) const;

  /// Throws ConfigError for the first key that no call above asked for.
  void Finish() const;

  /// The location "file:line:col" of `key` (or of this map if it is absent) and its path.
  std::string LocationOf(const std::string& key) const;
  std::string PathOf(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;

  /// Checks one value: throws "<key>: must be <condition>, got <value>" when `ok` is false.
  void Require(bool ok, const std::string& key, const std::string& condition, double value) const;
  /// Fails unless `value` (read from `key`, or its default) is within `bounds`; `what` names the
  /// kind ("an integer ") in the message.
  void RequireWithin(const std::string& key, double value, const Bounds& bounds,
                     const char* what) const;

 private:
  YAML::Node Scalar(const std::string& key) const;
  void Use(const std::string& key);
  template <typename T>
  T Parse(const std::string& key, std::optional<T> fallback, const char* expected);
  std::optional<double> Quantity(const std::string& small, const std::string& si,
                                 double si_per_small, std::optional<Bounds> small_bounds);

  YAML::Node node_;
  YAML::Node anchor_;  // node_ if present, else the parent: what locations point at
  std::string path_;
  const YamlSource* source_;
  std::set<std::string> used_;
};

/// Reruns a model's own validation and reports its complaint at the scenario key it names: the
/// check throws std::invalid_argument("<key>: <problem>").
template <typename Check>
void ValidateAt(YamlMap& map, Check&& check) {
  try {
    check();
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    const auto colon = message.find(": ");
    map.Fail(map.GivenAs(message.substr(0, colon)), message.substr(colon + 2));
  }
}

/// The location string for a node.
std::string LocationOf(const YAML::Node& node, const std::string& path, const YamlSource& source);

}  // namespace gearsim::sim
