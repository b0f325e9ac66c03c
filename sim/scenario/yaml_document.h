#pragma once
// Parsing one YAML document strictly. yaml-cpp accepts, and we refuse: text that is not UTF-8, a
// second document, a key given twice in one mapping (yaml-cpp keeps both; a lookup sees the first
// and an emitter writes both), a key that is not plain text, an alias inside the node it names (a
// cycle) and documents that nest or expand (aliases) without bound.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {

/// Mappings and lists may nest this deep; the deepest scene needs 6.
inline constexpr int kMaxYamlDepth = 32;
/// A document may have at most this many nodes, counting each use of an alias again (a few
/// aliases of aliases multiply a small file into billions).
inline constexpr std::size_t kMaxYamlNodes = 1000000;

/// The one document in `text`, to be placed at the dotted key `path` ("" for a whole file; a --set
/// value's key) which errors name. Throws ConfigError at `origin` (file:line:col when it has
/// lines, else its label) for YAML syntax and for everything the header lists.
YAML::Node ParseYamlDocument(const std::string& text, const YamlOrigin& origin,
                             const std::string& path = "");

}  // namespace gearsim::sim
