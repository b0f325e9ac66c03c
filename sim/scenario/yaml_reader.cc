#include "sim/scenario/yaml_reader.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "sim/core/errors.h"
#include "sim/core/units.h"
#include "sim/scenario/schema.h"

namespace gearsim::sim {
namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string Shown(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list";
  return "nothing";
}

}  // namespace

bool Bounds::Contains(double value) const {
  const bool above = low_open ? value > low : value >= low;
  const bool below = high_open ? value < high : value <= high;
  return above && below;
}

std::string Bounds::Text() const {
  return fmt::format("{}{}, {}{}", low_open ? "(" : "[", low, high, high_open ? ")" : "]");
}

Bounds Bounds::Scaled(double factor) const {
  return {low * factor, high * factor, low_open, high_open};
}

const YamlOrigin& YamlSource::OriginOf(std::string path) const {
  for (;;) {
    const auto found = origins.find(path);
    if (found != origins.end()) return found->second;
    GEARSIM_DEMAND(!path.empty());  // the root always has an origin
    const auto cut = path.find_last_of(".[");
    path.erase(cut == std::string::npos ? 0 : cut);
  }
}

void YamlSource::Attribute(const std::string& path, YamlOrigin origin) {
  for (auto it = origins.begin(); it != origins.end();) {
    const std::string& key = it->first;
    const bool below = !path.empty() && key.size() > path.size() && key.rfind(path, 0) == 0 &&
                       (key[path.size()] == '.' || key[path.size()] == '[');
    it = below || (path.empty() && !key.empty()) ? origins.erase(it) : std::next(it);
  }
  origins[path] = std::move(origin);
}

std::string LocationOf(const YAML::Node& node, const std::string& path, const YamlSource& source) {
  const YamlOrigin& origin = source.OriginOf(path);
  const YAML::Mark mark = node.Mark();
  if (!origin.has_lines || mark.is_null()) return origin.label;
  return fmt::format("{}:{}:{}", origin.label, mark.line + 1, mark.column + 1);
}

YamlMap::YamlMap(const YAML::Node& node, std::string path, const YamlSource& source,
                 const YAML::Node& parent)
    : node_(node), anchor_(node.IsMap() ? node : parent), path_(std::move(path)), source_(&source) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw ConfigError(gearsim::sim::LocationOf(node_, path_, source),
                      path_.empty() ? "(top)" : path_,
                      "expected a mapping of keys, got " + Shown(node_));
  }
}

std::string WithoutIndices(std::string_view path) {
  std::string plain(path);
  for (auto open = plain.find('['); open != std::string::npos; open = plain.find('[', open + 1)) {
    plain.erase(open + 1, plain.find(']', open) - open - 1);
  }
  return plain;
}

void YamlMap::Use(const std::string& key) {
  used_.insert(key);
  if (source_->queried_keys) source_->queried_keys->insert(WithoutIndices(PathOf(key)));
}

bool YamlMap::Has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

std::string YamlMap::PathOf(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string YamlMap::LocationOf(const std::string& key) const {
  // A dotted key ("meshes.motor_load.stiffness_Nm_per_rad") points at the deepest node present.
  YAML::Node deepest = anchor_;
  std::string deepest_path = path_;
  YAML::Node node = node_;
  std::string path = path_;
  std::size_t begin = 0;
  while (node.IsMap()) {
    const std::size_t dot = key.find('.', begin);
    const std::string part = key.substr(begin, dot == std::string::npos ? dot : dot - begin);
    if (!node[part]) break;
    // reset() rebinds the handle; `node = ...` would overwrite the node it refers to (yaml-cpp's
    // assignment writes through), corrupting the document.
    node.reset(node[part]);
    path = path.empty() ? part : path + "." + part;
    deepest.reset(node);
    deepest_path = path;
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return gearsim::sim::LocationOf(deepest, deepest_path, *source_);
}

void YamlMap::Fail(const std::string& key, const std::string& problem) const {
  throw ConfigError(LocationOf(key), PathOf(key), problem);
}

void YamlMap::Require(bool ok, const std::string& key, const std::string& condition,
                      double value) const {
  if (!ok) Fail(key, fmt::format("must be {}, got {}", condition, value));
}

YAML::Node YamlMap::Scalar(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value.IsScalar()) Fail(key, "expected a single value, got " + Shown(value));
  return value;
}

template <typename T>
T YamlMap::Parse(const std::string& key, std::optional<T> fallback, const char* expected) {
  Use(key);
  if (!Has(key)) {
    if (!fallback) Fail(key, fmt::format("missing; expected {}", expected));
    return *fallback;
  }
  const std::string text = Scalar(key).Scalar();
  T value{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(static_cast<double>(value))) {
    Fail(key, fmt::format("expected {}, got '{}'", expected, text));
  }
  return value;
}

std::string YamlMap::GivenAs(const std::string& key) const {
  // A dotted key ("gears.motor.thinning_m") names its last part in the mapping above it.
  // Looked up through const nodes: a non-const operator[] may add the key it is asked for.
  const auto child = [](const YAML::Node& node, const std::string& part) { return node[part]; };
  YAML::Node parent = node_;
  std::size_t begin = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', begin)) {
    const YAML::Node next =
        parent.IsMap() ? child(parent, key.substr(begin, dot - begin)) : YAML::Node();
    if (!next) return key;
    parent.reset(next);  // reset: `=` would write through to the node it refers to
    begin = dot + 1;
  }
  const std::string leaf = key.substr(begin), prefix = key.substr(0, begin);
  if (!parent.IsMap() || child(parent, leaf)) return key;
  for (const auto& [si, edge] :
       {std::pair{"_m", "_mm"}, std::pair{"_rad", "_deg"}, std::pair{"_Pa", "_GPa"}}) {
    const std::string suffix = si;
    if (leaf.size() > suffix.size() && leaf.ends_with(suffix)) {
      const std::string variant = leaf.substr(0, leaf.size() - suffix.size()) + edge;
      if (child(parent, variant)) return prefix + variant;
    }
  }
  return key;
}

double YamlMap::Number(const std::string& key, std::optional<double> fallback) {
  return Parse<double>(key, fallback, "a finite number");
}

int YamlMap::Integer(const std::string& key, std::optional<int> fallback) {
  return Parse<int>(key, fallback, "an integer");
}

void YamlMap::RequireWithin(const std::string& key, double value, const Bounds& bounds,
                            const char* what) const {
  // A default is checked too: a bound may depend on other keys (the maglev's operating voltage
  // inside the driver's range).
  if (bounds.Contains(value)) return;
  Fail(key, Has(key) ? fmt::format("must be {}in {}, got {}", what, bounds.Text(), value)
                     : fmt::format("missing, and its default {} is outside {} here; give it", value,
                                   bounds.Text()));
}

Bounds YamlMap::Range(const std::string& key) const { return SchemaRange(PathOf(key)); }

double YamlMap::Number(const std::string& key, std::optional<double> fallback,
                       const Bounds& bounds) {
  const double value = Number(key, fallback);
  RequireWithin(key, value, bounds, "");
  return value;
}

int YamlMap::Integer(const std::string& key, std::optional<int> fallback, const Bounds& bounds) {
  const int value = Integer(key, fallback);
  RequireWithin(key, value, bounds, "an integer ");
  return value;
}

std::string YamlMap::Text(const std::string& key, std::optional<std::string> fallback) {
  Use(key);
  if (!Has(key)) {
    if (!fallback) Fail(key, "missing; expected a text value");
    return *fallback;
  }
  return Scalar(key).Scalar();
}

std::string YamlMap::Choice(const std::string& key, const std::vector<std::string>& choices,
                            std::optional<std::string> fallback) {
  if (!fallback && !Has(key)) Fail(key, fmt::format("missing; expected one of {}", Join(choices)));
  const std::string value = Text(key, fallback);
  for (const auto& choice : choices) {
    if (value == choice) return value;
  }
  Fail(key, fmt::format("unknown value '{}'; expected one of {}", value, Join(choices)));
}

std::optional<double> YamlMap::Quantity(const std::string& small, const std::string& si,
                                        double si_per_small, std::optional<Bounds> small_bounds) {
  Use(small);
  Use(si);
  if (Has(small) && Has(si)) Fail(si, fmt::format("give either {} or {}, not both", small, si));
  if (Has(small)) {
    return si_per_small * (small_bounds ? Number(small, std::nullopt, *small_bounds)
                                        : Number(small, std::nullopt));
  }
  if (Has(si)) {
    return small_bounds ? Number(si, std::nullopt, small_bounds->Scaled(si_per_small))
                        : Number(si, std::nullopt);
  }
  return std::nullopt;
}

std::optional<double> YamlMap::Angle(const std::string& base, std::optional<Bounds> deg_bounds) {
  return Quantity(base + "_deg", base + "_rad", DegToRad(1.0), deg_bounds);
}

std::optional<double> YamlMap::Modulus(const std::string& base, std::optional<Bounds> gpa_bounds) {
  return Quantity(base + "_GPa", base + "_Pa", 1e9, gpa_bounds);
}

std::optional<double> YamlMap::Length(const std::string& base, std::optional<Bounds> mm_bounds) {
  return Quantity(base + "_mm", base + "_m", MmToM(1.0), mm_bounds);
}

std::vector<double> YamlMap::NumberList(const std::string& key, bool optional,
                                        std::size_t max_length) {
  Use(key);
  std::vector<double> values;
  if (!Has(key)) {
    if (!optional) Fail(key, "missing; expected a list of numbers, e.g. [1, 0.5]");
    return values;
  }
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) Fail(key, "expected a list of numbers, got " + Shown(list));
  if (list.size() > max_length) {
    Fail(key, fmt::format("at most {} numbers, got {}", max_length, list.size()));
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string text = list[i].IsScalar() ? list[i].Scalar() : "";
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(value)) {
      throw ConfigError(gearsim::sim::LocationOf(list[i], PathOf(key), *source_),
                        fmt::format("{}[{}]", PathOf(key), i),
                        fmt::format("expected a finite number, got {}", Shown(list[i])));
    }
    values.push_back(value);
  }
  return values;
}

YamlMap YamlMap::Map(const std::string& key) {
  Use(key);
  if (!Has(key)) return YamlMap(YAML::Node(), PathOf(key), *source_, anchor_);
  // `reference:` with nothing after it is a section left empty by mistake, not "all defaults":
  // the section's own required keys would otherwise be reported missing, far from the null.
  if (node_[key].IsNull()) {
    // The null has no place of its own (yaml-cpp marks where the next token starts): the key's.
    for (const auto& entry : node_) {
      if (entry.first.Scalar() != key) continue;
      throw ConfigError(gearsim::sim::LocationOf(entry.first, PathOf(key), *source_), PathOf(key),
                        "given with no value (null); expected a mapping of keys (leave the key "
                        "out for its defaults)");
    }
  }
  return YamlMap(node_[key], PathOf(key), *source_);
}

std::vector<YamlMap> YamlMap::MapList(const std::string& key) {
  Use(key);
  std::vector<YamlMap> items;
  if (!Has(key)) return items;
  const YAML::Node list = node_[key];
  if (!list.IsSequence()) Fail(key, "expected a list, got " + Shown(list));
  for (std::size_t i = 0; i < list.size(); ++i) {
    items.emplace_back(list[i], fmt::format("{}[{}]", PathOf(key), i), *source_);
  }
  return items;
}

void YamlMap::Finish() const {
  if (!node_ || !node_.IsMap()) return;
  std::vector<std::string> known(used_.begin(), used_.end());
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (used_.count(key)) continue;
    throw ConfigError(gearsim::sim::LocationOf(entry.first, PathOf(key), *source_), PathOf(key),
                      fmt::format("unknown key; expected one of {}", Join(known)));
  }
}

}  // namespace gearsim::sim
