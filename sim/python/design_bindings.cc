// _gearsim.design and _gearsim.tune: `gearsim design KIND` and `gearsim design tune` over the
// library's DesignRequest and TuneRequest, whose fields Python sets by name.

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>

#include "sim/core/errors.h"
#include "sim/design/design.h"
#include "sim/design/tune_report.h"
#include "sim/design/tune_verify.h"
#include "sim/design/tuner.h"
#include "sim/python/bindings.h"
#include "sim/scenario/scenario_loader.h"

namespace py = pybind11;

namespace gearsim::python {
namespace {

sim::DesignKind KindNamed(const std::string& name) {
  if (name == "pid") return sim::DesignKind::kPid;
  if (name == "place") return sim::DesignKind::kPlace;
  if (name == "integral") return sim::DesignKind::kIntegral;
  throw ConfigError("kind=" + name, "kind", "expected pid, place or integral");
}

py::tuple Design(const std::string& scene, const std::vector<std::string>& overrides,
                 const sim::DesignRequest& request) {
  sim::DesignOutcome outcome;
  {
    py::gil_scoped_release unlocked;
    outcome = sim::Design(sim::LoadScenario(scene, overrides), request);
  }
  return py::make_tuple(outcome.report, outcome.scene_yaml);
}

// A finished tuning: what `design tune` prints and writes, and its --verify on request.
struct Tuning {
  sim::ScenarioConfig base;
  sim::TuneRequest request;
  sim::TuneOutcome outcome;
  std::string report, scene_yaml;

  std::vector<std::pair<std::string, double>> parameters() const {
    std::vector<std::pair<std::string, double>> named;
    const auto& p = outcome.structure.parameters();
    for (std::size_t i = 0; i < p.size(); ++i)
      named.emplace_back(p[i].name, outcome.best.values[i]);
    return named;
  }
  // The trade-off's files in `folder` when the specs bind; "" when drawn, else why not.
  std::string WriteTradeOff(const std::string& folder) const {
    std::filesystem::create_directories(folder);
    return sim::WriteTradeOff(folder, outcome);
  }
  py::tuple Verify(double play_deg, const std::string& label) const {
    sim::Verification v;
    {
      py::gil_scoped_release unlocked;
      v = sim::VerifyTuned(base, scene_yaml, label, outcome, play_deg);
    }
    return py::make_tuple(sim::VerificationReport(base, outcome, v), v.tuned_passed);
  }
};

std::unique_ptr<Tuning> Tune(const std::string& scene, const std::vector<std::string>& overrides,
                             const sim::TuneRequest& request,
                             const std::function<void(const std::string&, int, int)>& progress) {
  py::gil_scoped_release unlocked;
  sim::ScenarioConfig base = sim::LoadScenario(scene, overrides);
  sim::TuneOutcome outcome = sim::Tune(base, request, [&](const sim::TuneProgress& p) {
    if (!progress) return;
    py::gil_scoped_acquire locked;
    progress(p.phase, p.search, p.searches);
  });
  std::string report = sim::TuneReport(base, request, outcome);
  std::string yaml = sim::TunedScene(base, outcome, report);
  return std::make_unique<Tuning>(
      Tuning{std::move(base), request, std::move(outcome), std::move(report), std::move(yaml)});
}

void BindDesignRequest(py::module_& m) {
  using R = sim::DesignRequest;
  py::class_<R>(m, "DesignRequest")
      .def(py::init(
               [](const std::string& kind) { return sim::DefaultDesignRequest(KindNamed(kind)); }),
           py::arg("kind"))
      .def_readwrite("settling_time_s", &R::settling_time_s)
      .def_readwrite("overshoot_pct", &R::overshoot_pct)
      .def_readwrite("damping", &R::damping)
      .def_readwrite("phase_margin_deg", &R::phase_margin_deg)
      .def_readwrite("alpha", &R::alpha)
      .def_readwrite("derivative_ratio", &R::derivative_ratio)
      .def_readwrite("retune_kp", &R::retune_kp)
      .def_readwrite("retune_ki", &R::retune_ki)
      .def_readwrite("retune_kd", &R::retune_kd)
      .def_readwrite("derivative_filter_s", &R::derivative_filter_s)
      .def_readwrite("observer_speedup", &R::observer_speedup)
      .def_readwrite("settling_band_pct", &R::settling_band_pct);
}

void BindTuneRequest(py::module_& m) {
  using R = sim::TuneRequest;
  py::class_<R>(m, "TuneRequest")
      .def(py::init<>())
      .def_readwrite("structure", &R::structure)
      .def_readwrite("min_distance", &R::min_distance)
      .def_readwrite("searches", &R::searches)
      .def_readwrite("scan_points", &R::scan_points)
      .def_readwrite("evaluations_per_search", &R::evaluations_per_search)
      .def_readwrite("seed", &R::seed)
      .def_readwrite("span_decades", &R::span_decades)
      .def_readwrite("least_energy", &R::least_energy)
      .def_readwrite("headroom", &R::headroom)
      .def_readwrite("explain", &R::explain)
      .def_readwrite("front_points", &R::front_points)
      .def_readwrite("front_relaxation", &R::front_relaxation);
}

}  // namespace

void BindDesign(py::module_& m) {
  BindDesignRequest(m);
  BindTuneRequest(m);
  m.def("design", &Design, py::arg("scene"), py::arg("overrides"), py::arg("request"));
  py::class_<Tuning>(m, "Tuning")
      .def_readonly("report", &Tuning::report)
      .def_readonly("scene_yaml", &Tuning::scene_yaml)
      .def_property_readonly("met", [](const Tuning& t) { return t.outcome.best.met; })
      .def_property_readonly("structure",
                             [](const Tuning& t) { return t.outcome.structure.description(); })
      .def_property_readonly("parameters", &Tuning::parameters)
      .def_property_readonly("evaluations", [](const Tuning& t) { return t.outcome.evaluations; })
      .def_property_readonly("has_trade_off",
                             [](const Tuning& t) { return !t.outcome.front.empty(); })
      .def("write_trade_off", &Tuning::WriteTradeOff, py::arg("folder"))
      .def("verify", &Tuning::Verify, py::arg("play_deg"), py::arg("label"));
  m.def("tune", &Tune, py::arg("scene"), py::arg("overrides"), py::arg("request"),
        py::arg("progress"));
}

}  // namespace gearsim::python
