#include "module.h"

#include <chrono>
#include <exception>
#include <future>
#include <thread>

#include "explora/version.h"

namespace explora::python {

void run_interruptibly(const std::function<void()>& work, std::atomic<bool>& stop) {
  std::exception_ptr failure;
  bool interrupted = false;
  {
    std::promise<void> done;
    std::future<void> finished = done.get_future();
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        failure = std::current_exception();
      }
      done.set_value();
    });
    while (finished.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (interrupted) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        // the KeyboardInterrupt is pending in this thread; it is raised once the work has stopped
        interrupted = true;
        stop = true;
        PyErr_Clear();
      }
    }
    worker.join();
  }
  if (failure) std::rethrow_exception(failure);
  if (interrupted) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
}

}  // namespace explora::python

PYBIND11_MODULE(_explora, m) {
  namespace py = pybind11;
  m.doc() = "explora: multi-robot exploration and SLAM trials, recorded in SQLite (docs/python.md)";
  m.attr("code_version") = explora::code_version();
  explora::python::bind_errors(m);
  explora::python::bind_run(m);
  explora::python::bind_database(m);
  explora::python::bind_render(m);
  explora::python::bind_strategy(m);
}
