// The Python module `t3tune`: the library's workflows with numpy in and out (README, "Python").
#include <pybind11/pybind11.h>

#include "py_bindings.hpp"
#include "t3tune/core/input_error.hpp"

PYBIND11_MODULE(t3tune, m) {
  m.doc() = R"doc(t3tune: type-3 fuzzy models and tuned controllers for chained-form wheeled robots.

Models:     Model.load / Model.from_dict / Model.grid, model.save, model.evaluate (numpy in, numpy out)
Workflows:  identify (a log -> a model), simulate (a config -> trajectory + summary),
            tune (a spec -> tuned gains, with a progress callback; Ctrl-C keeps the best so far),
            export (a parameter file -> parameter file + C code)
Errors:     InputError (a ValueError) with the command line's one-line messages, naming the file or key.)doc";
  m.attr("__version__") = T3TUNE_VERSION;
  // t3tune::InputError -> t3tune.InputError(ValueError), with the library's one-line message.
  pybind11::register_exception<t3tune::InputError>(m, "InputError", PyExc_ValueError);
  m.attr("InputError").attr("__doc__") =
      "Bad input (a file, key, option or array): one line naming the file and the line or key, as the command line "
      "prints it. A subclass of ValueError.";
  t3tune::python::BindModel(m);
  t3tune::python::BindWorkflows(m);
}
