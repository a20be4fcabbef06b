#include "columns.h"

#include <pybind11/numpy.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace explora::python {

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& e : j) out.append(to_python(e));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : j.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    default: return py::none();
  }
}

Columns::Column& Columns::column(const std::string& name, Kind kind) {
  auto it = index_.find(name);
  if (it == index_.end()) {
    Column c;
    c.name = name;
    c.kind = kind;
    it = index_.emplace(name, columns_.size()).first;
    columns_.push_back(std::move(c));
  }
  Column& c = columns_[it->second];
  if (c.kind != kind) {
    // int and float meet as float; anything else as object
    const bool numeric = (c.kind == Kind::kInt || c.kind == Kind::kFloat) && (kind == Kind::kInt || kind == Kind::kFloat);
    promote(c, numeric ? Kind::kFloat : Kind::kObject);
  }
  // the rows this column missed so far, then a slot for this row (kept when set twice)
  const std::size_t row = rows_ - 1;
  pad(c, row);
  if (c.present.size() == row) {
    pad(c, row + 1);
    c.present.back() = 1;
  }
  return c;
}

void Columns::pad(Column& c, std::size_t rows) {
  while (c.present.size() < rows) {
    c.present.push_back(0);
    c.floats.push_back(std::numeric_limits<double>::quiet_NaN());
    c.ints.push_back(0);
    c.bools.push_back(-1);
    c.objects.emplace_back(py::none());
  }
}

void Columns::promote(Column& c, Kind kind) {
  for (std::size_t r = 0; r < c.present.size(); ++r) {
    if (!c.present[r]) continue;
    if (kind == Kind::kFloat && c.kind == Kind::kInt) c.floats[r] = static_cast<double>(c.ints[r]);
    if (kind == Kind::kObject) {
      switch (c.kind) {
        case Kind::kFloat: c.objects[r] = py::float_(c.floats[r]); break;
        case Kind::kInt: c.objects[r] = py::int_(c.ints[r]); break;
        case Kind::kBool: c.objects[r] = py::bool_(c.bools[r] == 1); break;
        case Kind::kObject: break;
      }
    }
  }
  c.kind = kind;
}

void Columns::set(const std::string& name, double v) {
  Column& c = column(name, Kind::kFloat);
  if (c.kind == Kind::kObject) c.objects.back() = py::float_(v);
  else c.floats.back() = v;
}

void Columns::set(const std::string& name, std::int64_t v) {
  Column& c = column(name, Kind::kInt);
  if (c.kind == Kind::kObject) c.objects.back() = py::int_(v);
  else if (c.kind == Kind::kFloat) c.floats.back() = static_cast<double>(v);
  else c.ints.back() = v;
}

void Columns::set(const std::string& name, bool v) {
  Column& c = column(name, Kind::kBool);
  if (c.kind == Kind::kObject) c.objects.back() = py::bool_(v);
  else c.bools.back() = v ? 1 : 0;
}

void Columns::set(const std::string& name, const std::string& v) { set(name, py::object(py::str(v))); }

void Columns::set(const std::string& name, py::object v) { column(name, Kind::kObject).objects.back() = std::move(v); }

void Columns::set_flattened(const std::string& prefix, const nlohmann::json& object) {
  for (const auto& [k, v] : object.items()) {
    const std::string name = prefix.empty() ? k : prefix + "." + k;
    switch (v.type()) {
      case nlohmann::json::value_t::object: set_flattened(name, v); break;
      case nlohmann::json::value_t::boolean: set(name, v.get<bool>()); break;
      case nlohmann::json::value_t::number_integer: set(name, v.get<std::int64_t>()); break;
      case nlohmann::json::value_t::number_unsigned: set(name, static_cast<std::int64_t>(v.get<std::uint64_t>())); break;
      case nlohmann::json::value_t::number_float: set(name, v.get<double>()); break;
      case nlohmann::json::value_t::string: set(name, v.get_ref<const std::string&>()); break;
      default: set(name, to_python(v)); break;
    }
  }
}

py::object Columns::to_dataframe() {
  py::dict data;
  for (Column& c : columns_) {
    pad(c, rows_);
    bool missing = false;
    for (std::uint8_t p : c.present) missing = missing || !p;
    py::object values;
    if (c.kind == Kind::kInt && missing) {
      for (std::size_t r = 0; r < rows_; ++r)
        if (c.present[r]) c.floats[r] = static_cast<double>(c.ints[r]);
      c.kind = Kind::kFloat;
    }
    if (c.kind == Kind::kBool && missing) {
      for (std::size_t r = 0; r < rows_; ++r)
        c.objects[r] = c.bools[r] < 0 ? py::object(py::none()) : py::object(py::bool_(c.bools[r] == 1));
      c.kind = Kind::kObject;
    }
    switch (c.kind) {
      case Kind::kFloat: values = py::array_t<double>(static_cast<py::ssize_t>(rows_), c.floats.data()); break;
      case Kind::kInt: values = py::array_t<std::int64_t>(static_cast<py::ssize_t>(rows_), c.ints.data()); break;
      case Kind::kBool: {
        py::array_t<bool> a(static_cast<py::ssize_t>(rows_));
        auto w = a.mutable_unchecked<1>();
        for (std::size_t r = 0; r < rows_; ++r) w(static_cast<py::ssize_t>(r)) = c.bools[r] == 1;
        values = a;
        break;
      }
      case Kind::kObject: {
        py::list l(rows_);
        for (std::size_t r = 0; r < rows_; ++r) l[r] = c.objects[r];
        values = l;
        break;
      }
    }
    data[py::str(c.name)] = values;
  }
  return py::module_::import("pandas").attr("DataFrame")(data);
}

}  // namespace explora::python
