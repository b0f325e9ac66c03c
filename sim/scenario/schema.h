#pragma once
// The scenario's keys, each once: the names a file may give it by (the unit pairs `_deg`/`_rad`,
// `_mm`/`_m`), its unit, its default, its range (what a real bench can have: the loader checks
// the static ones from here), and what it means and applies to. scenes/README.md's key tables
// are made from it (`gearsim keys`), and a test holds it to the keys the loader reads.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/scenario/yaml_reader.h"

namespace gearsim::sim {

struct KeyRow {
  std::string_view table;  // "plant.servo", "metrics", ...: where scenes/README.md lists it
  std::vector<std::string_view> keys;  // every name it may be given by; list items as `[]`
  std::string_view unit, default_text;
  /// The static range, in the unit of the first name (deg or mm for a pair), checked by the
  /// loader; none where the range depends on other keys (then `range_text` says it).
  std::optional<Bounds> range;
  std::string_view range_unit;  // "deg", "mm" or "": the unit the range is in, for the table
  std::string_view range_note;  // what the table adds after the range
  std::string_view range_text;  // a range that depends on other keys, in words
  std::string_view meaning;
};

/// Every row, in the order of scenes/README.md.
const std::vector<KeyRow>& SchemaRows();

/// The row that lists `path` (a dotted key path as the loader reads it, list indices as `[]` or
/// `[3]`; a pair's base, e.g. `plant.gears.motor.module`, finds its `_mm`/`_deg` name), or nullptr.
const KeyRow* RowOf(std::string_view path);

/// The static range of `path`. A key the schema gives no static range is a bug in the loader
/// (InternalError), found by the tests, which load every key.
Bounds SchemaRange(std::string_view path);

/// A row as a person reads it: its default (the record's, where the schema leaves it to the
/// structs) and its range in words.
struct KeyDoc {
  std::string table;
  std::vector<std::string> names;
  std::string unit, default_text, range_text, meaning;
};
std::vector<KeyDoc> KeyDocs();

/// The tables, in order ("top", "simulation", ...), and each as scenes/README.md shows it.
std::vector<std::string_view> KeyTables();
std::string KeyTable(std::string_view table);

}  // namespace gearsim::sim
