// C++ errors as Python exceptions: InputError (bad input: file, line, column, key, value, rule)
// becomes explora.InputError, a ValueError; any other engine error explora.Error, a RuntimeError.
// Both classes live in explora/errors.py so that they carry plain attributes.
#include <exception>

#include "explora/error.h"
#include "module.h"

namespace explora::python {

void bind_errors(py::module_& /*m*/) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const py::object cls = py::module_::import("explora.errors").attr("InputError");
      const py::object error = cls(e.what(), py::arg("file") = e.where().file, py::arg("line") = e.where().line,
                                   py::arg("column") = e.where().column, py::arg("key") = e.key(),
                                   py::arg("value") = e.value(), py::arg("rule") = e.rule());
      PyErr_SetObject(cls.ptr(), error.ptr());
    } catch (const py::error_already_set&) {
      throw;  // a Python exception (a strategy's, KeyboardInterrupt) stays what it was
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::exception& e) {
      const py::object cls = py::module_::import("explora.errors").attr("Error");
      PyErr_SetObject(cls.ptr(), cls(e.what()).ptr());
    }
  });
}

}  // namespace explora::python
