#pragma once
// How the record writes a value: shared by the scenario record and the descriptors' sections.

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "controllers/pid.h"
#include "controllers/transfer_function.h"

namespace gearsim::sim::record {

/// The shortest decimal that reads back as the same double (fmt's default), as the loader's
/// from_chars reads it.
std::string Number(double value);
/// A flow list of such numbers.
YAML::Node List(const std::vector<double>& values);
const char* AntiWindupName(controllers::AntiWindup a);
/// A transfer function as its num/den polynomials.
YAML::Node Block(const controllers::TransferFunction& tf);

}  // namespace gearsim::sim::record
