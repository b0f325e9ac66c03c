#pragma once
// Where plants and controllers report named signals, "component.quantity_unit" (STYLE.md 4).

#include <string_view>

namespace gearsim {

class SignalSink {
 public:
  virtual ~SignalSink() = default;
  virtual void Add(std::string_view name, double value) = 0;
};

}  // namespace gearsim
