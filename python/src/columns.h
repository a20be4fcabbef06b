// Typed columns built in C++ and handed to pandas as one DataFrame: numbers as numpy arrays
// (float64, int64, bool), text and nested values as Python objects. A value missing from some
// rows makes an int column float (NaN) and a bool column object (None).
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <vector>

namespace explora::python {

namespace py = pybind11;

/// A JSON value as the Python value json.loads would give.
py::object to_python(const nlohmann::json& value);

class Columns {
 public:
  /// Starts a new row; values set before the next call belong to it, the others stay missing.
  void next_row() { ++rows_; }
  void set(const std::string& name, double v);
  void set(const std::string& name, std::int64_t v);
  void set(const std::string& name, int v) { set(name, static_cast<std::int64_t>(v)); }
  void set(const std::string& name, bool v);
  void set(const std::string& name, const std::string& v);
  void set(const std::string& name, py::object v);
  /// Every leaf of a JSON object under its dotted path ("slam.ekf.association").
  void set_flattened(const std::string& prefix, const nlohmann::json& object);
  /// A pandas DataFrame with the columns in the order they first appeared (the last call: it
  /// pads every column to the full height).
  py::object to_dataframe();

 private:
  enum class Kind { kFloat, kInt, kBool, kObject };
  struct Column {
    std::string name;
    Kind kind = Kind::kFloat;
    std::vector<double> floats;  // kFloat, and kInt promoted
    std::vector<std::int64_t> ints;
    std::vector<std::int8_t> bools;  // -1 missing
    std::vector<py::object> objects;
    std::vector<std::uint8_t> present;
  };
  Column& column(const std::string& name, Kind kind);
  static void pad(Column& c, std::size_t rows);  // missing values up to `rows`
  void promote(Column& c, Kind kind);
  std::vector<Column> columns_;
  std::unordered_map<std::string, std::size_t> index_;
  std::size_t rows_ = 0;
};

}  // namespace explora::python
