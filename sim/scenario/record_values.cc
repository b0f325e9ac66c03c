#include "sim/scenario/record_values.h"

#include <fmt/format.h>

namespace gearsim::sim::record {

std::string Number(double value) { return fmt::format("{}", value); }

YAML::Node List(const std::vector<double>& values) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (double v : values) list.push_back(Number(v));
  list.SetStyle(YAML::EmitterStyle::Flow);
  return list;
}

const char* AntiWindupName(controllers::AntiWindup a) {
  switch (a) {
    case controllers::AntiWindup::kNone:
      return "none";
    case controllers::AntiWindup::kClamp:
      return "clamp";
    case controllers::AntiWindup::kBackCalculation:
      return "back_calculation";
  }
  return "";
}

YAML::Node Block(const controllers::TransferFunction& tf) {
  YAML::Node b;
  b["num"] = List(tf.num);
  b["den"] = List(tf.den);
  return b;
}

}  // namespace gearsim::sim::record
