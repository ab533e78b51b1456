// Conversions between Python objects and the library's types for the module's bindings: JSON values, paths,
// tables of columns, and checked views of numpy arrays. Every rejection is a t3tune::InputError (Python's
// t3tune.InputError) naming the argument, never a crash.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "t3tune/core/csv_table.hpp"

namespace t3tune::python {

namespace py = pybind11;

// None, bool, int, float, str, mappings with str keys, and sequences (lists, tuples, 1-D or n-D numpy arrays) of
// these. `source` and `key` name the value in messages ("config: scenario.t_final: NaN is not allowed").
nlohmann::json JsonFromPython(py::handle value, const std::string& source, const std::string& key = "");
py::object PythonFromJson(const nlohmann::json& j);

// A str or an os.PathLike.
bool IsPathLike(py::handle value);
std::string PathFromPython(py::handle value, const std::string& what);

// Every column as a 1-D float64 numpy array (a copy), in the table's order.
py::dict ColumnsToDict(const CsvTable& table);

// A float64 array: a numpy array must already be float64 (anything else is refused, naming its dtype); other
// objects (lists, tuples, numbers) are converted. Any strides are accepted.
py::array Float64Array(py::handle value, const std::string& what);

// The rows of a 2-D float64 array (n, cols) as strided reads; `what` names the argument in messages.
struct Points {
  const char* data = nullptr;
  py::ssize_t rows = 0, cols = 0;
  py::ssize_t row_stride = 0, col_stride = 0;  // bytes
  bool contiguous_rows = false;                // each row's values are adjacent doubles

  double At(py::ssize_t r, py::ssize_t c) const {
    return *reinterpret_cast<const double*>(data + r * row_stride + c * col_stride);
  }
  const double* Row(py::ssize_t r) const { return reinterpret_cast<const double*>(data + r * row_stride); }
};

// Checks the number of columns and that no value is NaN. Throws InputError.
Points CheckedPoints(const py::array& array, py::ssize_t cols, const std::string& what);

// A table from a mapping {name: 1-D array-like} (every column the same length, finite float64 values). Rows are
// numbered from 1 in line_of_row, so that messages name the row.
CsvTable TableFromColumns(py::handle mapping, const std::string& what);

}  // namespace t3tune::python
