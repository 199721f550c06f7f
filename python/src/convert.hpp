// What the bindings share: JSON to and from Python objects, the package's exceptions and the
// translation of the SDK's exceptions into them.
#pragma once

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>

namespace segue::python {

namespace py = pybind11;

// A Python object made of dicts, lists, str, numbers, bool and None (NumPy arrays and scalars too:
// as lists and numbers) as JSON; a TypeError for anything else. `what` names it in the error.
nlohmann::json to_json(py::handle object, const char *what);
// JSON as Python objects (dict, list, str, int, float, bool, None).
py::object from_json(const nlohmann::json &value);
py::object from_json(const nlohmann::ordered_json &value);

// A task failed (segue.TaskFailed: a check failed or the run stopped; exit 1 of `segue run`).
struct TaskFailedError : std::runtime_error {
   using std::runtime_error::runtime_error;
};

// segue.Error and its subclasses InputError (also a ValueError), PluginError and TaskFailed (also
// RuntimeErrors), added to `module`; and the translator of the SDK's exceptions into them.
void register_exceptions(py::module_ &module);

} // namespace segue::python
