#include "py_convert.hpp"

#include <cmath>

#include "t3tune/core/atomic_file.hpp"
#include "t3tune/core/input_error.hpp"

namespace t3tune::python {
namespace {

std::string TypeName(py::handle value) { return py::str(py::type::handle_of(value).attr("__name__")); }

std::string Where(const std::string& source, const std::string& key) {
  return key.empty() ? source + ": " : source + ": " + key + ": ";
}

}  // namespace

nlohmann::json JsonFromPython(py::handle value, const std::string& source, const std::string& key) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value) || py::isinstance(value, py::module_::import("numpy").attr("bool_"))) {
    return value.cast<bool>();
  }
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::float_>(value) || py::isinstance(value, py::module_::import("numpy").attr("floating"))) {
    const double v = value.cast<double>();
    if (!std::isfinite(v)) {
      throw InputError(Where(source, key) + FormatDouble(v) + " is not allowed (finite numbers only)");
    }
    return v;
  }
  if (py::isinstance<py::int_>(value) || py::isinstance(value, py::module_::import("numpy").attr("integer"))) {
    try {
      return value.cast<long long>();
    } catch (const py::cast_error&) {
      throw InputError(Where(source, key) + "integer out of range");
    }
  }
  if (py::isinstance<py::array>(value)) return JsonFromPython(value.attr("tolist")(), source, key);
  if (py::isinstance<py::dict>(value) || py::hasattr(value, "keys")) {
    nlohmann::json j = nlohmann::json::object();
    for (py::handle k : value.attr("keys")()) {
      if (!py::isinstance<py::str>(k)) {
        throw InputError(Where(source, key) + "keys must be strings, got " + TypeName(k));
      }
      const std::string name = k.cast<std::string>();
      j[name] = JsonFromPython(value[k], source, key.empty() ? name : key + "." + name);
    }
    return j;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    nlohmann::json j = nlohmann::json::array();
    size_t i = 0;
    for (py::handle item : value) {
      j.push_back(JsonFromPython(item, source, key + "[" + std::to_string(i++) + "]"));
    }
    return j;
  }
  throw InputError(Where(source, key) + "cannot use a value of type " + TypeName(value) +
                   " (expected None, bool, int, float, str, dict or list)");
}

py::object PythonFromJson(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const nlohmann::json& v : j) l.append(PythonFromJson(v));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = PythonFromJson(it.value());
      return std::move(d);
    }
    default: return py::none();
  }
}

bool IsPathLike(py::handle value) {
  return py::isinstance<py::str>(value) || py::isinstance(value, py::module_::import("os").attr("PathLike"));
}

std::string PathFromPython(py::handle value, const std::string& what) {
  if (!IsPathLike(value)) throw InputError(what + ": expected a path (str or os.PathLike), got " + TypeName(value));
  return py::str(py::module_::import("os").attr("fspath")(value)).cast<std::string>();
}

py::dict ColumnsToDict(const CsvTable& table) {
  py::dict d;
  for (size_t c = 0; c < table.names.size(); ++c) {
    const std::vector<double>& v = table.columns[c];
    d[py::str(table.names[c])] = py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
  }
  return d;
}

py::array Float64Array(py::handle value, const std::string& what) {
  if (py::isinstance<py::array>(value)) {
    py::array a = py::reinterpret_borrow<py::array>(value);
    if (!a.dtype().is(py::dtype::of<double>())) {
      throw InputError(what + ": expected dtype float64, got " + py::str(a.dtype()).cast<std::string>() +
                       " (convert with .astype(numpy.float64))");
    }
    return a;
  }
  try {
    return py::module_::import("numpy").attr("asarray")(value, py::arg("dtype") = "float64");
  } catch (const py::error_already_set&) {
    throw InputError(what + ": cannot read a value of type " + TypeName(value) + " as float64 numbers");
  }
}

Points CheckedPoints(const py::array& a, py::ssize_t cols, const std::string& what) {
  if (a.ndim() != 2) {
    throw InputError(what + ": expected a 2-D array (points, " + std::to_string(cols) + "), got " +
                     std::to_string(a.ndim()) + " dimensions");
  }
  if (a.shape(1) != cols) {
    throw InputError(what + ": expected " + std::to_string(cols) + " columns (one per model input), got " +
                     std::to_string(a.shape(1)));
  }
  Points p;
  p.data = static_cast<const char*>(a.data());
  p.rows = a.shape(0);
  p.cols = cols;
  p.row_stride = a.strides(0);
  p.col_stride = a.strides(1);
  p.contiguous_rows = p.col_stride == static_cast<py::ssize_t>(sizeof(double)) || cols <= 1;
  for (py::ssize_t r = 0; r < p.rows; ++r) {
    for (py::ssize_t c = 0; c < cols; ++c) {
      if (std::isnan(p.At(r, c))) {
        throw InputError(what + ": [" + std::to_string(r) + ", " + std::to_string(c) + "] is NaN");
      }
    }
  }
  return p;
}

CsvTable TableFromColumns(py::handle mapping, const std::string& what) {
  CsvTable table;
  size_t rows = 0;
  for (py::handle k : mapping.attr("keys")()) {
    if (!py::isinstance<py::str>(k)) throw InputError(what + ": column names must be strings, got " + TypeName(k));
    const std::string name = k.cast<std::string>();
    const py::array a = Float64Array(mapping[k], what + ": column '" + name + "'");
    if (a.ndim() != 1) {
      throw InputError(what + ": column '" + name + "': expected a 1-D array, got " + std::to_string(a.ndim()) +
                       " dimensions");
    }
    const size_t n = static_cast<size_t>(a.shape(0));
    if (table.names.empty()) {
      rows = n;
    } else if (n != rows) {
      throw InputError(what + ": column '" + name + "' has " + std::to_string(n) + " rows; column '" +
                       table.names[0] + "' has " + std::to_string(rows));
    }
    std::vector<double> v(n);
    const char* base = static_cast<const char*>(a.data());
    for (size_t r = 0; r < n; ++r) {
      v[r] = *reinterpret_cast<const double*>(base + static_cast<py::ssize_t>(r) * a.strides(0));
      if (!std::isfinite(v[r])) {
        throw InputError(what + ": column '" + name + "': row " + std::to_string(r + 1) + " is " + FormatDouble(v[r]) +
                         " (finite numbers only)");
      }
    }
    if (table.FindColumn(name) >= 0) throw InputError(what + ": column '" + name + "' is given twice");
    table.names.push_back(name);
    table.columns.push_back(std::move(v));
  }
  for (size_t r = 0; r < rows; ++r) table.line_of_row.push_back(static_cast<long>(r + 1));
  return table;
}

}  // namespace t3tune::python
