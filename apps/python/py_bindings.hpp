// The module's parts, one Bind* per source file (module.cpp calls them in order).
#pragma once

#include <pybind11/pybind11.h>

#include "t3tune/fuzzy/fls_evaluator.hpp"
#include "t3tune/fuzzy/fls_model.hpp"

namespace t3tune::python {

namespace py = pybind11;

// t3tune.Model: the model with its evaluator's layout and flat parameters (built once, read-only after) and a
// workspace for one-point calls made with the GIL held.
struct PyModel {
  explicit PyModel(FlsModel m);
  FlsModel model;
  FlsLayout layout;
  FlsFlatParameters parameters;
  FlsWorkspace<double> workspace;
};

void BindModel(py::module_& m);      // py_model.cpp
void BindWorkflows(py::module_& m);  // py_workflows.cpp: identify, simulate, tune, export

}  // namespace t3tune::python
