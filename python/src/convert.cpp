// JSON <-> Python and the package's exceptions (convert.hpp).
#include "convert.hpp"

#include <segue/files/files.hpp>
#include <segue/host/errors.hpp>
#include <segue/host/fit.hpp>
#include <segue/task/errors.hpp>
#include <segue/task/json_reader.hpp>

#include <fmt/format.h>

#include <cstring>

namespace segue::python {
namespace {

// The exception types live as long as the interpreter (never released: a translator may run
// until the very end).
PyObject *input_error = nullptr;
PyObject *plugin_error = nullptr;
PyObject *task_failed = nullptr;

PyObject *new_exception(const char *name, PyObject *base, PyObject *also, const char *doc) {
   py::tuple bases =
       also ? py::make_tuple(py::handle(base), py::handle(also)) : py::make_tuple(py::handle(base));
   PyObject *type = PyErr_NewExceptionWithDoc(name, doc, bases.ptr(), nullptr);
   if (type == nullptr)
      throw py::error_already_set();
   return type;
}

// The SDK's one-line message as the exception's: bytes that are not UTF-8 (a file's own garbage
// quoted in the message) are replaced (U+FFFD), as a terminal shows them.
void raise(PyObject *type, const char *message) {
   PyObject *text = PyUnicode_DecodeUTF8(message, Py_ssize_t(std::strlen(message)), "replace");
   if (text == nullptr) {
      PyErr_SetString(type, "(an error message that cannot be decoded)");
      return;
   }
   PyErr_SetObject(type, text);
   Py_DECREF(text);
}

} // namespace

nlohmann::json to_json(py::handle object, const char *what) {
   const auto  json = py::module_::import("json");
   const auto  fallback = py::cpp_function([what](py::handle value) -> py::object {
      if (py::hasattr(value, "tolist")) // NumPy arrays and scalars
         return value.attr("tolist")();
      throw py::type_error(fmt::format("{}: a {} is not JSON (use dict, list, str, numbers, bool, "
                                         "None)",
                                        what,
                                        std::string(py::str(value.get_type().attr("__name__")))));
   });
   std::string text;
   try {
      text = py::str(
          json.attr("dumps")(object, py::arg("default") = fallback, py::arg("allow_nan") = false));
   } catch (py::error_already_set &e) {
      if (!e.matches(PyExc_ValueError) || e.matches(PyExc_RecursionError))
         throw; // a TypeError (not JSON) stays one
      throw task::InputError(
          fmt::format("{}: {}", what, std::string(py::str(e.value())))); // NaN, inf
   }
   return nlohmann::json::parse(text);
}

py::object from_json(const nlohmann::json &value) {
   return py::module_::import("json").attr("loads")(value.dump());
}

py::object from_json(const nlohmann::ordered_json &value) {
   return py::module_::import("json").attr("loads")(value.dump());
}

void register_exceptions(py::module_ &module) {
   PyObject *error = new_exception("segue.Error", PyExc_Exception, nullptr,
                                   "Base of the errors of segue: one-line messages as the "
                                   "`segue` command prints them.");
   input_error = new_exception("segue.InputError", error, PyExc_ValueError,
                               "Bad input: a manifest, data, config or model file (or a value "
                               "given from Python) is wrong; the message names the file and the "
                               "field (JSON pointer). `segue` exits with 2 for these.");
   plugin_error = new_exception("segue.PluginError", error, PyExc_RuntimeError,
                                "A skill plugin (or a Python skill) misbehaved. `segue` exits "
                                "with 3 for these.");
   task_failed = new_exception("segue.TaskFailed", error, PyExc_RuntimeError,
                               "A task failed: a check failed or the run was stopped safely. "
                               "`segue` exits with 1 for these.");
   module.attr("Error") = py::handle(error);
   module.attr("InputError") = py::handle(input_error);
   module.attr("PluginError") = py::handle(plugin_error);
   module.attr("TaskFailed") = py::handle(task_failed);
   py::register_exception_translator([](std::exception_ptr pending) {
      try {
         if (pending)
            std::rethrow_exception(pending);
      } catch (const task::InputError &e) {
         raise(input_error, e.what());
      } catch (const files::FileError &e) {
         raise(input_error, e.what());
      } catch (const host::DemonstrationError &e) {
         raise(input_error, e.what());
      } catch (const host::ConfigError &e) {
         raise(input_error, e.what());
      } catch (const host::SkillNotFoundError &e) {
         raise(input_error, e.what());
      } catch (const task::PluginFailure &e) {
         raise(plugin_error, e.what());
      } catch (const host::PluginError &e) {
         raise(plugin_error, e.what());
      } catch (const TaskFailedError &e) {
         raise(task_failed, e.what());
      } catch (const nlohmann::json::exception &e) {
         raise(input_error, e.what());
      }
   });
}

} // namespace segue::python
