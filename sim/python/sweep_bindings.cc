// _gearsim.batch and _gearsim.study: `gearsim batch` over BatchOptions and `gearsim study
// backlash` over StudyOptions, progress called back with the GIL held.

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "sim/batch/batch.h"
#include "sim/core/errors.h"
#include "sim/python/bindings.h"
#include "sim/study/cycle_map_report.h"
#include "sim/study/study.h"

namespace py = pybind11;

namespace gearsim::python {
namespace {

using ProgressCallback = std::function<void(std::size_t, std::size_t)>;

std::function<void(const sim::Progress&)> Forwarded(const ProgressCallback& progress) {
  if (!progress) return nullptr;
  return [progress](const sim::Progress& p) {
    py::gil_scoped_acquire locked;
    progress(p.done, p.total);
  };
}

py::dict Batch(const std::string& sweep_file, const std::string& out, int jobs,
               const std::string& shard, bool save_runs, double point_timeout_s,
               const std::string& colour_by, const ProgressCallback& progress) {
  sim::BatchCounts c;
  {
    py::gil_scoped_release unlocked;
    sim::BatchOptions options;
    options.shard = sim::ParseShard(shard);
    options.out = out;
    options.jobs = jobs;
    options.save_runs = save_runs;
    options.point_timeout_s = point_timeout_s;
    options.colour_by = colour_by;
    options.progress = Forwarded(progress);
    c = sim::RunBatch(sim::LoadSweep(sweep_file), options);
  }
  py::dict counts;
  counts["total"] = c.total;
  counts["already_done"] = c.skipped;
  counts["ok"] = c.ok;
  counts["spec_failed"] = c.spec_failed;
  counts["diverged"] = c.diverged;
  counts["invalid"] = c.invalid;
  counts["error"] = c.error;
  counts["exit_code"] = sim::ExitCodeOf(c);
  return counts;
}

sim::StudyQuantity QuantityNamed(const std::string& name) {
  if (name == "play") return sim::StudyQuantity::kPlay;
  if (name == "centre_distance_error") return sim::StudyQuantity::kCentreDistanceError;
  if (name == "thinning") return sim::StudyQuantity::kThinning;
  if (name == "runout") return sim::StudyQuantity::kRunout;
  if (name == "grade") return sim::StudyQuantity::kGrade;
  if (name == "set_point") return sim::StudyQuantity::kSetPoint;
  throw ConfigError("quantity=" + name, "quantity",
                    "expected play, centre_distance_error, thinning, runout, grade or set_point");
}

py::dict Study(sim::StudyOptions options, const std::string& quantity,
               const ProgressCallback& progress) {
  options.quantity = QuantityNamed(quantity);
  options.progress = Forwarded(progress);
  sim::StudyResult result;
  {
    py::gil_scoped_release unlocked;
    result = sim::RunBacklashStudy(options);
  }
  std::vector<std::string> tolerances;
  for (const sim::ToleranceAnswer& t : result.tolerances) {
    tolerances.push_back(sim::ToleranceText(options, t));
  }
  py::dict d;
  d["worst_case"] = result.worst_case;
  d["worst_video"] =
      result.worst_video ? py::object(py::str(result.worst_video->string())) : py::none();
  d["tolerances"] = tolerances;
  d["swept_key"] = sim::SweptKeyOf(options).keys_text();
  d["exit_code"] = sim::ExitCodeOf(result);
  return d;
}

void BindStudyOptions(py::module_& m) {
  using O = sim::StudyOptions;
  py::class_<O>(m, "StudyOptions")
      .def(py::init<>())
      .def_readwrite("scenes", &O::scenes)
      .def_readwrite("values", &O::values)
      .def_readwrite("mesh", &O::mesh)
      .def_readwrite("wheels", &O::wheels)
      .def_readwrite("overrides", &O::overrides)
      .def_readwrite("kick_deg_s", &O::kick_deg_s)
      .def_readwrite("seed", &O::seed)
      .def_readwrite("window_s", &O::window_s)
      .def_readwrite("jobs", &O::jobs)
      .def_property(
          "out", [](const O& o) { return o.out.string(); },
          [](O& o, const std::string& out) { o.out = out; })
      .def_readwrite("video_worst", &O::video_worst)
      .def_readwrite("command_line", &O::command_line)
      .def_readwrite("map_gain_scales", &O::map_gain_scales)
      .def_readwrite("map_restitutions", &O::map_restitutions)
      .def_readwrite("max_cycle_deg", &O::max_cycle_deg);
}

}  // namespace

void BindSweeps(py::module_& m) {
  m.def("batch", &Batch, py::arg("sweep"), py::arg("out"), py::arg("jobs"), py::arg("shard"),
        py::arg("save_runs"), py::arg("point_timeout_s"), py::arg("colour_by"),
        py::arg("progress"));
  BindStudyOptions(m);
  m.def("study", &Study, py::arg("options"), py::arg("quantity"), py::arg("progress"));
  m.def(
      "sweep_range",
      [](const std::string& text, const std::string& name, bool signed_values) {
        return sim::ParseSweepRange(text, name, signed_values);
      },
      py::arg("text"), py::arg("name"), py::arg("signed_values"));
}

}  // namespace gearsim::python
