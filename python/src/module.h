// The parts of the Python module `explora._explora` (docs/python.md); each file binds one concept.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <functional>

namespace explora::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_run(py::module_& m);
void bind_database(py::module_& m);
void bind_render(py::module_& m);
void bind_strategy(py::module_& m);

/// Runs `work` on a thread of its own with the GIL released, while the calling (main) thread
/// checks for signals every 50 ms: on Ctrl-C `stop` is set, the work is left to end as it
/// chooses, and then KeyboardInterrupt is raised. Python strategies called from the work take
/// the GIL on their thread. Exceptions of `work` are rethrown here.
void run_interruptibly(const std::function<void()>& work, std::atomic<bool>& stop);

}  // namespace explora::python
