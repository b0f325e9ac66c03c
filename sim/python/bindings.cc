// _gearsim: the C++ half of the Python module `gearsim` (sim/python/gearsim/__init__.py holds
// the Python half, its classes and documentation). Each function does what its CLI subcommand
// does, through the same library calls, so a result is bit-identical to the CLI's; results cross
// as JSON text (the metrics.json text itself) and as one numpy array per recorded signal.
// The GIL is released while C++ works, so Python threads run scenarios in parallel.

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sim/analysis/analysis.h"
#include "sim/batch/batch.h"
#include "sim/core/errors.h"
#include "sim/core/version.h"
#include "sim/run/run_outputs.h"
#include "sim/run/run_scenario.h"
#include "sim/scenario/scenario_loader.h"
#include "sim/scenario/schema.h"

namespace py = pybind11;

namespace {

using gearsim::sim::Recorder;

// Raises the Python exception class `name` of the package, built from `args`: the classes live in
// Python (gearsim/__init__.py) so that users can catch and construct them as ordinary classes.
void RaiseAs(const char* name, const py::tuple& args) {
  const py::object type = py::module_::import("gearsim").attr(name);
  const py::object error = type(*args);
  PyErr_SetObject(type.ptr(), error.ptr());
}

void TranslateErrors(std::exception_ptr thrown) {
  try {
    if (thrown) std::rethrow_exception(thrown);
  } catch (const gearsim::ConfigError& e) {
    RaiseAs("ConfigError", py::make_tuple(e.what(), e.location(), e.key(), e.problem()));
  } catch (const gearsim::SimulationError& e) {
    RaiseAs("SimulationError", py::make_tuple(e.what(), e.time_s(), e.signal(), e.problem()));
  } catch (const gearsim::InternalError& e) {
    RaiseAs("InternalError", py::make_tuple(e.what()));
  }
}

// A run's record, kept in C++ until Python asks for a column: numpy is needed only then.
class Record {
 public:
  explicit Record(Recorder recorder) : recorder_(std::move(recorder)) {}
  std::vector<std::string> names() const { return recorder_.names(); }
  std::size_t rows() const { return recorder_.rows(); }
  py::array_t<double> times() const { return Array(recorder_.times()); }
  py::array_t<double> column(const std::string& name) const {
    for (std::size_t c = 0; c < recorder_.names().size(); ++c) {
      if (recorder_.names()[c] != name) continue;
      py::array_t<double> values(static_cast<py::ssize_t>(recorder_.rows()));
      double* out = values.mutable_data();
      for (std::size_t r = 0; r < recorder_.rows(); ++r) out[r] = recorder_.At(r, c);
      return values;
    }
    throw py::key_error(name);
  }

 private:
  static py::array_t<double> Array(const std::vector<double>& v) {
    return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
  }
  Recorder recorder_;
};

// Runs a scene as `gearsim run` does; with `out`, writes DIR/timeseries.csv and metrics.json.
py::tuple Run(const std::string& scene, const std::vector<std::string>& overrides,
              const std::optional<std::string>& out) {
  std::string metrics;
  std::unique_ptr<Record> record;
  {
    py::gil_scoped_release unlocked;
    const gearsim::sim::ScenarioConfig config = gearsim::sim::LoadScenario(scene, overrides);
    gearsim::sim::RunResult result = gearsim::sim::RunScenario(config);
    if (out) gearsim::sim::WriteRunOutputs(*out, config, result);
    metrics = gearsim::sim::MetricsJson(config, result).dump();
    record = std::make_unique<Record>(std::move(result.recorder));
  }
  return py::make_tuple(metrics, std::move(record));
}

std::string Load(const std::string& scene, const std::vector<std::string>& overrides) {
  py::gil_scoped_release unlocked;
  return gearsim::sim::ScenarioJson(gearsim::sim::LoadScenario(scene, overrides)).dump();
}

std::string Analyze(const std::string& scene, const std::vector<std::string>& overrides) {
  py::gil_scoped_release unlocked;
  const gearsim::sim::ScenarioConfig config = gearsim::sim::LoadScenario(scene, overrides);
  return gearsim::sim::ToJson(gearsim::sim::AnalyzeScenario(config)).dump();
}

py::dict Batch(const std::string& sweep_file, const std::string& out, int jobs,
               const std::string& shard, bool save_runs, double point_timeout_s,
               const std::function<void(std::size_t, std::size_t)>& progress) {
  gearsim::sim::BatchCounts c;
  {
    py::gil_scoped_release unlocked;
    gearsim::sim::BatchOptions options;
    options.shard = gearsim::sim::ParseShard(shard);
    options.out = out;
    options.jobs = jobs;
    options.save_runs = save_runs;
    options.point_timeout_s = point_timeout_s;
    if (progress) {
      options.progress = [&progress](const gearsim::sim::Progress& p) {
        py::gil_scoped_acquire locked;
        progress(p.done, p.total);
      };
    }
    c = gearsim::sim::RunBatch(gearsim::sim::LoadSweep(sweep_file), options);
  }
  py::dict counts;
  counts["total"] = c.total;
  counts["already_done"] = c.skipped;
  counts["ok"] = c.ok;
  counts["spec_failed"] = c.spec_failed;
  counts["diverged"] = c.diverged;
  counts["invalid"] = c.invalid;
  counts["error"] = c.error;
  counts["exit_code"] = gearsim::sim::ExitCodeOf(c);
  return counts;
}

}  // namespace

PYBIND11_MODULE(_gearsim, m) {
  m.doc() = "The C++ half of gearsim's Python module; use `import gearsim`.";
  py::register_exception_translator(TranslateErrors);
  py::class_<Record>(m, "Record")
      .def_property_readonly("names", &Record::names)
      .def_property_readonly("rows", &Record::rows)
      .def("times", &Record::times)
      .def("column", &Record::column, py::arg("name"));
  m.def("run", &Run, py::arg("scene"), py::arg("overrides"), py::arg("out"));
  m.def("load", &Load, py::arg("scene"), py::arg("overrides"));
  m.def("analyze", &Analyze, py::arg("scene"), py::arg("overrides"));
  m.def("batch", &Batch, py::arg("sweep"), py::arg("out"), py::arg("jobs"), py::arg("shard"),
        py::arg("save_runs"), py::arg("point_timeout_s"), py::arg("progress"));
  m.def("keys", [] {
    py::list rows;
    for (const gearsim::sim::KeyDoc& d : gearsim::sim::KeyDocs()) {
      py::dict row;
      row["table"] = d.table;
      row["names"] = d.names;
      row["unit"] = d.unit;
      row["default"] = d.default_text;
      row["range"] = d.range_text;
      row["meaning"] = d.meaning;
      rows.append(row);
    }
    return rows;
  });
  m.attr("version") = gearsim::Version();
}
