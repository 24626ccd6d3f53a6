// The Python extension module uavmpc._uavmpc (pybind11; docs/python.md). The package
// apps/python/uavmpc/__init__.py wraps it: JSON texts become dicts, scenarios come from files,
// YAML text or dicts. The stepping class is uavmpc::Stepper itself (lib/api), bound with numpy
// arrays: a step converts nothing when its arrays are float64 and contiguous.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/analyze.hpp"
#include "io/design_report.hpp"
#include "io/runner.hpp"
#include "scenario/build.hpp"
#include "scenario/loader.hpp"
#include "uavmpc/stepper.hpp"

namespace py = pybind11;

namespace {

using Array = py::array_t<double, py::array::c_style>;    // 1-D: contiguous; safe casts only
using Matrix2 = py::array_t<double, py::array::f_style>;  // 2-D: column-major (Eigen's order)
using ColMajorMap = Eigen::Map<const Eigen::MatrixXd>;

/// A validated scenario and what it was made from (the Stepper designs from the same text).
struct PyScenario {
  std::string text, source;
  std::vector<std::string> overrides;
  uavmpc::scenario::Scenario s;
};

PyScenario Load(const std::string& text, const std::string& source, const std::vector<std::string>& overrides) {
  return PyScenario{text, source, overrides, uavmpc::scenario::LoadScenarioText(text, source, overrides)};
}

std::vector<std::string> Names(const std::vector<uavmpc::scenario::SignalInfo>& v) {
  std::vector<std::string> out;
  for (const auto& x : v) out.push_back(x.name);
  return out;
}

Eigen::Map<const Eigen::VectorXd> Vec(const Array& a, const char* what, bool scalar_ok = false) {
  if (a.ndim() != 1 && !(scalar_ok && a.ndim() == 0))
    throw uavmpc::Error(uavmpc::Error::Kind::kInvalidArgument, std::string("Stepper.step: ") + what +
                                                                   " must be a 1-D array (got " +
                                                                   std::to_string(a.ndim()) + " dimensions)");
  return {a.data(), static_cast<Eigen::Index>(a.size())};
}

py::array_t<double> Copy(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  std::memcpy(out.mutable_data(), v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
  return out;
}

py::array_t<double> CopyMatrix(const Eigen::MatrixXd& m) {
  py::array_t<double, py::array::f_style> out({m.rows(), m.cols()});
  if (m.size()) std::memcpy(out.mutable_data(), m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
  return out;
}

/// u(t_k): the reference preview r is (ny, n ≤ 1 + P) (column j at t_k + jΔt), or 1-D: for one
/// output its preview, for several r(t_k) held; None: the scenario's references.
py::array_t<double> Step(uavmpc::Stepper& c, const Array& y, const std::optional<Matrix2>& r,
                         const std::optional<Array>& d, const std::optional<Array>& x) {
  const auto ym = Vec(y, "the measurement y", c.num_outputs() == 1);
  static const Eigen::VectorXd kEmpty;
  const Eigen::Map<const Eigen::VectorXd> dm =
      d ? Vec(*d, "the measured disturbance d") : Eigen::Map<const Eigen::VectorXd>(kEmpty.data(), 0);
  const Eigen::Map<const Eigen::VectorXd> xm =
      x ? Vec(*x, "the plant state x") : Eigen::Map<const Eigen::VectorXd>(kEmpty.data(), 0);
  if (!r) return Copy(c.Step(ym, c.ReferencePreview(), dm, xm));
  const Matrix2& a = *r;
  const auto ny = static_cast<Eigen::Index>(c.num_outputs());
  if (a.ndim() == 2) return Copy(c.Step(ym, ColMajorMap(a.data(), a.shape(0), a.shape(1)), dm, xm));
  if (a.ndim() == 1 && ny == 1) return Copy(c.Step(ym, ColMajorMap(a.data(), 1, a.shape(0)), dm, xm));
  if (a.ndim() == 1) return Copy(c.Step(ym, ColMajorMap(a.data(), a.shape(0), 1), dm, xm));
  if (a.ndim() == 0) return Copy(c.Step(ym, ColMajorMap(a.data(), 1, 1), dm, xm));
  throw uavmpc::Error(uavmpc::Error::Kind::kInvalidArgument,
                      "Stepper.step: the reference preview must be (ny, columns), 1-D or a scalar (got " +
                          std::to_string(a.ndim()) + " dimensions)");
}

}  // namespace

PYBIND11_MODULE(_uavmpc, m) {
  m.doc() = "uavmpc's C++ core (use the package uavmpc, docs/python.md)";
  static py::exception<uavmpc::Error> scenario_error(m, "ScenarioError", PyExc_ValueError);
  static py::exception<uavmpc::Error> numerical_error(m, "NumericalError", PyExc_ArithmeticError);
  // Every library error becomes a Python exception with the tool's message: a scenario error
  // (file:line:col: key: message; .location and .key) a ScenarioError (a ValueError), a wrong
  // argument a ValueError, a numerical failure a NumericalError (an ArithmeticError), a file an OSError.
  py::register_exception_translator([](std::exception_ptr p) {
    auto raise_scenario = [](const std::string& what, const std::string& location, const std::string& key) {
      py::object e = py::reinterpret_borrow<py::object>(scenario_error)(what);  // an instance, to set attributes
      e.attr("location") = location;
      e.attr("key") = key;
      PyErr_SetObject(scenario_error.ptr(), e.ptr());
    };
    try {
      if (p) std::rethrow_exception(p);
    } catch (const uavmpc::Error& e) {
      switch (e.kind()) {
        case uavmpc::Error::Kind::kScenario:
          return raise_scenario(e.what(), e.location(), e.key());
        case uavmpc::Error::Kind::kInvalidArgument:
          PyErr_SetString(PyExc_ValueError, e.what());
          return;
        case uavmpc::Error::Kind::kNumerical:
          PyErr_SetString(numerical_error.ptr(), e.what());
          return;
      }
    } catch (const uavmpc::scenario::ScenarioError& e) {
      raise_scenario(e.what(), e.location(), e.path());
    } catch (const uavmpc::InvalidArgument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const uavmpc::NumericalError& e) {
      PyErr_SetString(numerical_error.ptr(), e.what());
    } catch (const uavmpc::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  m.def("version", &uavmpc::Version);
  m.def("read_text", &uavmpc::scenario::ReadScenarioText, py::arg("path"));

  py::class_<PyScenario>(m, "Scenario")
      .def_property_readonly("name", [](const PyScenario& p) { return p.s.name; })
      .def_property_readonly("description", [](const PyScenario& p) { return p.s.description; })
      .def_property_readonly("source", [](const PyScenario& p) { return p.source; })
      .def_property_readonly("overrides", [](const PyScenario& p) { return p.overrides; })
      .def_property_readonly("text", [](const PyScenario& p) { return p.text; })
      .def_property_readonly("sample_time", [](const PyScenario& p) { return p.s.simulation.sample_time; })
      .def_property_readonly("duration", [](const PyScenario& p) { return p.s.simulation.duration; })
      .def_property_readonly("input_names", [](const PyScenario& p) { return Names(p.s.plant.inputs); })
      .def_property_readonly("output_names", [](const PyScenario& p) { return Names(p.s.plant.outputs); })
      .def_property_readonly("state_names", [](const PyScenario& p) { return Names(p.s.plant.states); })
      .def("effective_yaml", [](const PyScenario& p) { return uavmpc::scenario::ToYaml(p.s); });
  m.def("load", &Load, py::arg("text"), py::arg("source"), py::arg("overrides"));

  // run: (columns, data (rows × columns), summary JSON, warnings, diverged, health message).
  m.def(
      "run",
      [](const PyScenario& p, bool summary) {
        uavmpc::io::RunParts parts;
        parts.summary = summary;
        uavmpc::io::RunOutput out;
        {
          py::gil_scoped_release release;
          out = uavmpc::io::RunScenario(p.s, "python: uavmpc.run(" + p.source + ")", parts);
        }
        const auto& trace = out.result.trace;
        return py::make_tuple(trace.columns(), CopyMatrix(trace.data()), out.summary_json, out.warnings,
                              out.result.health.diverged, out.result.health.message);
      },
      py::arg("scenario"), py::arg("summary") = true);
  m.def(
      "analyze",
      [](const PyScenario& p, bool loop_matrices) {
        std::vector<std::string> warnings;
        py::gil_scoped_release release;
        return uavmpc::io::AnalyzeScenario(p.s, "python: uavmpc.analyze(" + p.source + ")", loop_matrices, &warnings);
      },
      py::arg("scenario"), py::arg("loop_matrices") = false);
  m.def(
      "design_report",
      [](const PyScenario& p) { return uavmpc::io::DesignReport(p.s, uavmpc::scenario::BuildRun(p.s)); },
      py::arg("scenario"));

  py::enum_<uavmpc::StepStatus>(m, "StepStatus")
      .value("UNCONSTRAINED", uavmpc::StepStatus::kUnconstrained)
      .value("SOLVED", uavmpc::StepStatus::kSolved)
      .value("MAX_ITERATIONS", uavmpc::StepStatus::kMaxIterations)
      .value("INFEASIBLE", uavmpc::StepStatus::kInfeasible);

  py::class_<uavmpc::Stepper>(m, "Stepper")
      .def(py::init([](const PyScenario& p) { return uavmpc::Stepper::FromYaml(p.text, p.source, p.overrides); }),
           py::arg("scenario"))
      .def("step", &Step, py::arg("y"), py::arg("r") = py::none(), py::arg("d") = py::none(), py::arg("x") = py::none(),
           "u(t_k) for the next sample k from y(t_k) (ny), the reference preview r (ny x columns; None: the "
           "scenario's), the measured disturbances d and, for a full-state controller without an estimator, "
           "the plant state x")
      .def("reset", &uavmpc::Stepper::Reset)
      .def("reference_preview", [](uavmpc::Stepper& c) { return CopyMatrix(c.ReferencePreview()); })
      .def("disturbance_inputs", [](const uavmpc::Stepper& c, double t) { return Copy(c.DisturbanceInputs(t)); })
      .def("measured_disturbances", [](const uavmpc::Stepper& c, double t) { return Copy(c.MeasuredDisturbances(t)); })
      .def("set_applied_input_map", &uavmpc::Stepper::SetAppliedInputMap, py::arg("channel"), py::arg("gain"),
           py::arg("offset"))
      .def("design_report_json", &uavmpc::Stepper::DesignReportJson)
      .def("plant",
           [](const uavmpc::Stepper& c) {
             const auto p = c.Plant();
             py::dict d;
             d["A"] = CopyMatrix(p.A);
             d["B"] = CopyMatrix(p.B);
             d["C"] = CopyMatrix(p.C);
             d["D"] = CopyMatrix(p.D);
             d["num_control_inputs"] = p.num_control_inputs;
             d["num_model_states"] = p.num_model_states;
             d["initial_state"] = Copy(p.initial_state);
             d["initial_input"] = Copy(p.initial_input);
             d["input_delays"] = p.input_delays;
             d["input_sources"] = p.input_sources;
             return d;
           })
      .def_property_readonly("estimate", [](const uavmpc::Stepper& c) { return Copy(c.estimate()); })
      .def_property_readonly("last_step",
                             [](const uavmpc::Stepper& c) {
                               const auto& r = c.last_step();
                               py::dict d;
                               d["index"] = r.index;
                               d["time"] = r.time;
                               d["status"] = r.status;
                               d["iterations"] = r.iterations;
                               d["active"] = r.active;
                               d["slack"] = r.slack;
                               d["fallback"] = r.fallback;
                               d["solve_time_us"] = r.solve_time_us;
                               return d;
                             })
      .def_property_readonly("next_index", &uavmpc::Stepper::next_index)
      .def_property_readonly("name", &uavmpc::Stepper::name)
      .def_property_readonly("sample_time", &uavmpc::Stepper::sample_period)
      .def_property_readonly("duration", &uavmpc::Stepper::duration)
      .def_property_readonly("num_samples", &uavmpc::Stepper::num_samples)
      .def_property_readonly("num_inputs", &uavmpc::Stepper::num_inputs)
      .def_property_readonly("num_outputs", &uavmpc::Stepper::num_outputs)
      .def_property_readonly("num_states", &uavmpc::Stepper::num_states)
      .def_property_readonly("num_measured_disturbances", &uavmpc::Stepper::num_measured_disturbances)
      .def_property_readonly("preview_length", &uavmpc::Stepper::preview_length)
      .def_property_readonly("input_names", &uavmpc::Stepper::input_names)
      .def_property_readonly("output_names", &uavmpc::Stepper::output_names)
      .def_property_readonly("state_names", &uavmpc::Stepper::state_names)
      .def_property_readonly("measured_disturbance_names", &uavmpc::Stepper::measured_disturbance_names)
      .def_property_readonly("needs_plant_state", &uavmpc::Stepper::needs_plant_state)
      .def_property_readonly("has_estimator", &uavmpc::Stepper::has_estimator)
      .def_property_readonly("warnings", &uavmpc::Stepper::warnings);
}
