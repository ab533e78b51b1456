// t3tune.Model: load, save and evaluate FLS models (the model file format of the library, "t3fls/1").
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "py_bindings.hpp"
#include "py_convert.hpp"
#include "t3tune/core/input_error.hpp"
#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/io/model_file.hpp"

namespace t3tune::python {
namespace {

std::string InputNames(const FlsModel& m) {
  std::string s;
  for (size_t i = 0; i < m.inputs.size(); ++i) s += (i ? ", " : "") + m.inputs[i].name;
  return s;
}

// y (and the regressor halves) for n points, through the library's evaluator with one workspace for the
// batch. Runs without the GIL: it reads only the model's immutable layout and parameters and the points.
void EvaluatePoints(const PyModel& m, const Points& p, double* y, double* xi_upper, double* xi_lower) {
  FlsWorkspace<double> ws(m.layout);
  const FlsParameters<double> params = m.parameters.View();
  const int num_rules = m.layout.num_rules;
  std::unique_ptr<FlsRegressor<double>> reg;
  if (xi_upper != nullptr) reg = std::make_unique<FlsRegressor<double>>(m.layout);
  std::vector<double> x(static_cast<size_t>(p.cols));
  for (py::ssize_t r = 0; r < p.rows; ++r) {
    const double* row = p.Row(r);
    if (!p.contiguous_rows) {
      for (py::ssize_t c = 0; c < p.cols; ++c) x[static_cast<size_t>(c)] = p.At(r, c);
      row = x.data();
    }
    y[r] = EvaluateFls(m.layout, params, row, &ws, reg.get());
    if (reg) {
      std::copy(reg->upper.begin(), reg->upper.end(), xi_upper + r * num_rules);
      std::copy(reg->lower.begin(), reg->lower.end(), xi_lower + r * num_rules);
    }
  }
}

// One point (k values): the model's own workspace, with the GIL held (no thread hand-off or array for a
// microsecond's work).
py::object EvaluateOnePoint(PyModel& m, const py::array& a, bool regressor) {
  const py::ssize_t k = m.model.NumInputs();
  if (a.shape(0) != k) {
    throw InputError("evaluate: x has " + std::to_string(a.shape(0)) + " values; the model has " + std::to_string(k) +
                     " inputs (" + InputNames(m.model) + ")");
  }
  double row[16];
  std::vector<double> heap;
  double* x = row;
  if (k > 16) {
    heap.resize(static_cast<size_t>(k));
    x = heap.data();
  }
  const char* base = static_cast<const char*>(a.data());
  for (py::ssize_t c = 0; c < k; ++c) {
    x[c] = *reinterpret_cast<const double*>(base + c * a.strides(0));
    if (std::isnan(x[c])) throw InputError("evaluate: x: [" + std::to_string(c) + "] is NaN");
  }
  if (!regressor) return py::float_(EvaluateFls(m.layout, m.parameters.View(), x, &m.workspace));
  FlsRegressor<double> reg(m.layout);
  const double y = EvaluateFls(m.layout, m.parameters.View(), x, &m.workspace, &reg);
  const py::ssize_t rules = m.layout.num_rules;
  return py::make_tuple(y, py::array_t<double>(rules, reg.upper.data()), py::array_t<double>(rules, reg.lower.data()));
}

py::object Evaluate(PyModel& m, py::object x, bool regressor) {
  const py::array a = Float64Array(x, "evaluate: x");
  const py::ssize_t k = m.model.NumInputs();
  if (a.ndim() == 0) {
    throw InputError("evaluate: x is a scalar; expected " + std::to_string(k) + " values (" + InputNames(m.model) +
                     ") or an (n, " + std::to_string(k) + ") array");
  }
  if (a.ndim() == 1) return EvaluateOnePoint(m, a, regressor);
  const Points p = CheckedPoints(a, k, "evaluate: x");
  const py::ssize_t n = p.rows, rules = m.layout.num_rules;
  py::array_t<double> y(n);
  py::array_t<double> xi_upper, xi_lower;
  double* up = nullptr;
  double* lo = nullptr;
  if (regressor) {
    xi_upper = py::array_t<double>({n, rules});
    xi_lower = py::array_t<double>({n, rules});
    up = xi_upper.mutable_data();
    lo = xi_lower.mutable_data();
  }
  double* out = y.mutable_data();
  {
    py::gil_scoped_release release;
    EvaluatePoints(m, p, out, up, lo);
  }
  if (!regressor) return std::move(y);
  return py::make_tuple(y, xi_upper, xi_lower);
}

// Seconds for `repeats` passes of the library's evaluator over the points, timed in C++ (no Python in the
// loop): the baseline of bench/python_evaluate_bench.py.
double TimeCppBatch(const PyModel& m, py::object x, int repeats) {
  const py::array a = Float64Array(x, "x");
  const Points p = CheckedPoints(a, m.model.NumInputs(), "x");
  if (!p.contiguous_rows || p.row_stride != p.cols * static_cast<py::ssize_t>(sizeof(double))) {
    throw InputError("x: the timing baseline needs a C-contiguous array");
  }
  std::vector<double> y(static_cast<size_t>(p.rows));
  py::gil_scoped_release release;
  FlsWorkspace<double> ws(m.layout);
  const FlsParameters<double> params = m.parameters.View();
  const double* data = p.Row(0);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k) {
    for (py::ssize_t r = 0; r < p.rows; ++r) {
      y[static_cast<size_t>(r)] = EvaluateFls(m.layout, params, data + r * p.cols, &ws);
    }
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

PyModel ModelFromDict(py::object d) {
  return PyModel(ModelFromJson(JsonFromPython(d, "model"), "model"));
}

}  // namespace

PyModel::PyModel(FlsModel m)
    : model(std::move(m)), layout(model), parameters(model), workspace(layout) {}

void BindModel(py::module_& mod) {
  py::class_<PyModel>(mod, "Model", R"doc(
A type-1, interval type-2 or type-3 fuzzy logic system on a full rule grid (immutable).

Create one with Model.load(path), Model.from_dict(d) (the "t3fls/1" JSON layout) or Model.grid(...); identify()
returns one. Evaluate it at one point (k values, one per input, in input_names order) or at n points (an (n, k)
float64 array): every input is clamped to its centres' range; a point outside every MF support of an input gives
0. NaN inputs raise InputError.)doc")
      .def_static("load", [](py::object path) { return PyModel(ReadModelFile(PathFromPython(path, "path"))); },
                  py::arg("path"), "Reads a model file (JSON, \"format\": \"t3fls/1\").")
      .def_static("from_dict", &ModelFromDict, py::arg("d"),
                  "A model from the model file's JSON as a dict (validated).")
      .def_static(
          "grid",
          [](const std::string& type, const std::vector<std::string>& names,
             const std::vector<std::array<double, 2>>& ranges, const std::vector<int>& mfs, double upper_factor,
             double lower_factor) {
            FlsType t;
            if (!StringToFlsType(type, &t)) throw InputError("grid: type: expected t1, t2 or t3, got '" + type + "'");
            if (names.size() != ranges.size() || names.size() != mfs.size() || names.empty()) {
              throw InputError("grid: names, ranges and mfs need one entry per input");
            }
            for (size_t i = 0; i < mfs.size(); ++i) {
              if (mfs[i] < 2) throw InputError("grid: mfs[" + std::to_string(i) + "] must be >= 2");
            }
            FlsModel m = FlsModel::MakeGrid(t, names, ranges, mfs, upper_factor, lower_factor);
            std::string why;
            if (!m.IsValid(&why)) throw InputError("grid: " + why);
            return PyModel(std::move(m));
          },
          py::arg("type"), py::arg("names"), py::arg("ranges"), py::arg("mfs"), py::arg("upper_factor") = 1.5,
          py::arg("lower_factor") = 1.0,
          "Evenly spaced centres over each [lo, hi] range, widths upper_factor / lower_factor times the spacing,\n"
          "zero consequents, the default slices of the type ('t1', 't2', 't3').")
      .def("save", [](const PyModel& m, py::object path) { WriteModelFile(PathFromPython(path, "path"), m.model); },
           py::arg("path"), "Writes the model file atomically (numbers round-trip exactly).")
      .def("to_dict", [](const PyModel& m) { return PythonFromJson(ModelToJson(m.model)); },
           "The model file's JSON as a dict.")
      .def("evaluate", &Evaluate, py::arg("x"), py::arg("regressor") = false, R"doc(y of the model at x.

x: k floats (one point; returns a float) or an (n, k) float64 numpy array (returns an (n,) array); any strides.
The batch runs in C++ without the GIL. With regressor=True also returns xi_upper and xi_lower (shape (R,) or
(n, R), R = num_rules) with y = xi_upper . wbar + xi_lower . wlow, as a tuple (y, xi_upper, xi_lower).
Raises InputError for a wrong shape, a non-float64 array, or NaN.)doc")
      .def_property_readonly("type", [](const PyModel& m) { return std::string(FlsTypeToString(m.model.type)); },
                             "'t1', 't2' or 't3'")
      .def_property_readonly("input_names",
                             [](const PyModel& m) {
                               std::vector<std::string> v;
                               for (const FlsInput& in : m.model.inputs) v.push_back(in.name);
                               return v;
                             },
                             "the inputs' names, in the order of x's columns")
      .def_property_readonly("num_inputs", [](const PyModel& m) { return m.model.NumInputs(); })
      .def_property_readonly("num_rules", [](const PyModel& m) { return m.model.NumRules(); })
      .def("_time_cpp_batch", &TimeCppBatch, py::arg("x"), py::arg("repeats") = 1,
           "Seconds for repeats passes of the C++ evaluator over the rows "
           "of a C-contiguous (n, k) array, timed in C++ (a benchmark baseline).")
      .def("__repr__", [](const PyModel& m) {
        return "<t3tune.Model " + std::string(FlsTypeToString(m.model.type)) + ", inputs (" + InputNames(m.model) +
               "), " + std::to_string(m.model.NumRules()) + " rules>";
      });

  mod.def("load_model", [](py::object path) { return PyModel(ReadModelFile(PathFromPython(path, "path"))); },
          py::arg("path"), "The same as Model.load(path).");
  mod.def("save_model",
          [](const PyModel& m, py::object path) { WriteModelFile(PathFromPython(path, "path"), m.model); },
          py::arg("model"), py::arg("path"), "The same as model.save(path).");
  mod.def("evaluate", &Evaluate, py::arg("model"), py::arg("x"), py::arg("regressor") = false,
          "The same as model.evaluate(x, regressor).");
}

}  // namespace t3tune::python
