// Python skills behind the skill ABI (python_skill.hpp).
#include "python_skill.hpp"

#include "convert.hpp"

#include <segue/abi/segue.h>
#include <segue/host/errors.hpp>
#include <segue/host/skill_instance.hpp>

#include <fmt/format.h>
#include <pybind11/numpy.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <vector>

namespace segue::python {
namespace {

// A Python object that may be released from any thread: the GIL is taken for it (a task, with its
// skills, may be destroyed where the GIL was released, e.g. a demonstration's set-up in training).
struct PyRef {
   py::object object;
   explicit PyRef(py::object o) : object(std::move(o)) {}
   PyRef(const PyRef &) = delete;
   PyRef &operator=(const PyRef &) = delete;
   ~PyRef() {
      py::gil_scoped_acquire gil;
      object = py::object();
   }
};

// One instance: the ABI table first (the host's pointer is the table's address), the descriptor
// and every string it points to, and the Python object.
struct PySkill {
   segue_skill_t                        table{};
   segue_descriptor_t                   descriptor{};
   std::string                          id, name, version, description;
   std::vector<std::string>             channel_names;
   std::vector<segue_channel_t>         channels;
   std::vector<const segue_channel_t *> channel_pointers;
   std::unique_ptr<PyRef>               instance;
   std::vector<double>                  state; // the state handed to evaluate(), copied
};

PySkill *of(const segue_skill_t *self) {
   return static_cast<PySkill *>(self->plugin_data);
}

void set_error(segue_error_t *err, segue_status_t code, const std::string &message) {
   if (err == nullptr)
      return;
   err->code = code;
   const std::size_t n = std::min(message.size(), sizeof err->message - 1);
   std::memcpy(err->message, message.data(), n);
   err->message[n] = '\0';
}

// "ValueError: what": the exception in flight, one line (no traceback).
std::string one_line(const py::error_already_set &e) {
   std::string text = fmt::format("{}: {}", std::string(py::str(e.type().attr("__name__"))),
                                  std::string(py::str(e.value())));
   std::replace(text.begin(), text.end(), '\n', ' ');
   return text;
}

segue_status_t SEGUE_ABI skill_reset(const segue_skill_t *self, segue_error_t *err) {
   PySkill               *skill = of(self);
   py::gil_scoped_acquire gil;
   try {
      py::object instance = skill->instance->object;
      if (py::hasattr(instance, "reset"))
         instance.attr("reset")();
      return SEGUE_OK;
   } catch (py::error_already_set &e) {
      set_error(err, SEGUE_ERR_INTERNAL,
                fmt::format("{}: reset raised {}", skill->id, one_line(e)));
   } catch (const std::exception &e) {
      set_error(err, SEGUE_ERR_INTERNAL, fmt::format("{}: reset: {}", skill->id, e.what()));
   }
   return SEGUE_ERR_INTERNAL;
}

segue_status_t SEGUE_ABI skill_evaluate(const segue_skill_t *self,
                                        const segue_state_t *state,
                                        double               phase,
                                        double              *out,
                                        uint32_t             out_size,
                                        segue_error_t       *err) {
   PySkill               *skill = of(self);
   py::gil_scoped_acquire gil;
   try {
      // A copy: the skill may keep what it gets, the host's buffer is valid for the call only.
      py::array_t<double> values(py::ssize_t(state->values_size));
      std::copy(state->values, state->values + state->values_size, values.mutable_data());
      py::object result = skill->instance->object.attr("evaluate")(values, phase);
      auto       out_values =
          py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(result);
      if (!out_values) {
         PyErr_Clear();
         set_error(err, SEGUE_ERR_INTERNAL,
                   fmt::format("{}: evaluate returned a {}, not an array of {} numbers", skill->id,
                               std::string(py::str(result.get_type().attr("__name__"))), out_size));
         return SEGUE_ERR_INTERNAL;
      }
      if (out_values.size() != py::ssize_t(out_size)) {
         set_error(err, SEGUE_ERR_INTERNAL,
                   fmt::format("{}: evaluate returned {} values, its channels need {}", skill->id,
                               out_values.size(), out_size));
         return SEGUE_ERR_INTERNAL;
      }
      std::copy(out_values.data(), out_values.data() + out_size, out);
      return SEGUE_OK;
   } catch (py::error_already_set &e) {
      set_error(err, SEGUE_ERR_INTERNAL,
                fmt::format("{}: evaluate raised {}", skill->id, one_line(e)));
   } catch (const std::exception &e) {
      set_error(err, SEGUE_ERR_INTERNAL, fmt::format("{}: evaluate: {}", skill->id, e.what()));
   }
   return SEGUE_ERR_INTERNAL;
}

const void *SEGUE_ABI skill_extension(const segue_skill_t *, const char *) {
   return nullptr;
}

void SEGUE_ABI skill_destroy(const segue_skill_t *self) {
   delete of(self); // PyRef takes the GIL
}

segue_geometry_t geometry_of(const std::string &text, const std::string &where) {
   if (text == "euclidean")
      return SEGUE_GEOMETRY_EUCLIDEAN;
   if (text == "unit_quaternion")
      return SEGUE_GEOMETRY_UNIT_QUATERNION;
   if (text == "unit_vector")
      return SEGUE_GEOMETRY_UNIT_VECTOR;
   throw host::PluginError(fmt::format("{}: geometry '{}' (expected euclidean, unit_quaternion or "
                                       "unit_vector)",
                                       where, text));
}

segue_level_t level_of(const std::string &text, const std::string &where) {
   if (text == "target")
      return SEGUE_LEVEL_TARGET;
   if (text == "velocity")
      return SEGUE_LEVEL_VELOCITY;
   throw host::PluginError(
       fmt::format("{}: level '{}' (expected target or velocity)", where, text));
}

std::string text_attribute(py::handle object, const char *name, const std::string &fallback) {
   if (!py::hasattr(object, name) || object.attr(name).is_none())
      return fallback;
   const std::string text = py::str(object.attr(name));
   return text.empty() ? fallback : text;
}

// The instance of `cls` made from `config`, described by its `channels`.
std::unique_ptr<host::SkillInstance> make_instance(const std::shared_ptr<PyRef> &cls,
                                                   const std::string            &id,
                                                   const nlohmann::json         &config) {
   py::gil_scoped_acquire gil;
   auto                   skill = std::make_unique<PySkill>();
   skill->id = id;
   py::object instance;
   try {
      instance = cls->object(from_json(config));
   } catch (py::error_already_set &e) {
      // A config the class refuses: bad input (the manifest's /skills/N/config).
      if (e.matches(PyExc_ValueError) || e.matches(PyExc_KeyError) || e.matches(PyExc_TypeError))
         throw host::ConfigError(fmt::format("{}: {}", id, one_line(e)));
      throw host::PluginError(
          fmt::format("{}: creating the Python skill raised {}", id, one_line(e)));
   }
   skill->name = text_attribute(instance, "name", text_attribute(cls->object, "__name__", id));
   skill->version = text_attribute(instance, "version", "0.0.0");
   skill->description = text_attribute(instance, "description", "");
   try {
      const py::list channels = py::list(instance.attr("channels"));
      for (const auto item : channels) {
         const py::sequence c = py::reinterpret_borrow<py::sequence>(item);
         if (py::len(c) < 3 || py::len(c) > 4)
            throw host::PluginError(fmt::format("{}: a channel is (name, geometry, dim[, level]), "
                                                "got {}",
                                                id, std::string(py::repr(item))));
         segue_channel_t channel{};
         channel.struct_size = sizeof(segue_channel_t);
         skill->channel_names.push_back(py::str(c[0]));
         const std::string where = fmt::format("{}: channel '{}'", id, skill->channel_names.back());
         channel.geometry = geometry_of(py::str(c[1]), where);
         channel.dim = c[2].cast<uint32_t>();
         channel.level = level_of(py::len(c) == 4 ? std::string(py::str(c[3])) : "target", where);
         skill->channels.push_back(channel);
      }
   } catch (py::error_already_set &e) {
      throw host::PluginError(fmt::format("{}: its channels: {}", id, one_line(e)));
   } catch (const py::cast_error &e) {
      throw host::PluginError(fmt::format("{}: its channels: {}", id, e.what()));
   }
   // Pointers into the vectors only now that they no longer grow.
   for (std::size_t i = 0; i < skill->channels.size(); ++i) {
      skill->channels[i].name = skill->channel_names[i].c_str();
      skill->channel_pointers.push_back(&skill->channels[i]);
   }
   auto &d = skill->descriptor;
   d.struct_size = sizeof(segue_descriptor_t);
   d.id = skill->id.c_str();
   d.name = skill->name.c_str();
   d.version = skill->version.c_str();
   d.vendor = "python";
   d.description = skill->description.c_str();
   d.config_schema_json = nullptr;
   d.channel_count = uint32_t(skill->channels.size());
   d.channels = skill->channel_pointers.data();
   d.url = nullptr;
   d.keywords = nullptr;
   skill->instance = std::make_unique<PyRef>(std::move(instance));
   auto &t = skill->table;
   t.descriptor = &skill->descriptor;
   t.plugin_data = skill.get();
   t.reset = &skill_reset;
   t.evaluate = &skill_evaluate;
   t.get_extension = &skill_extension;
   t.destroy = &skill_destroy;
   const segue_skill_t *table = &skill.release()->table; // destroy() deletes it from now on
   // The GIL is not needed to adopt, but adopt() may call destroy(), which takes it: keep it.
   return host::SkillInstance::adopt(table, cls);
}

} // namespace

task::InProcessSkill python_skill_factory(py::handle cls, std::string &id) {
   const auto base = py::module_::import("segue").attr("Skill");
   if (!PyType_Check(cls.ptr()) || PyObject_IsSubclass(cls.ptr(), base.ptr()) != 1)
      throw py::type_error(
          fmt::format("skills: {} is not a subclass of segue.Skill", std::string(py::repr(cls))));
   if (!py::hasattr(cls, "id") || !py::isinstance<py::str>(cls.attr("id")))
      throw py::value_error(fmt::format("skills: {} has no `id` (a str, e.g. \"py.reach\")",
                                        std::string(py::repr(cls))));
   id = py::str(cls.attr("id"));
   auto owner = std::make_shared<PyRef>(py::reinterpret_borrow<py::object>(cls));
   return [owner, id](const nlohmann::json &config) { return make_instance(owner, id, config); };
}

} // namespace segue::python
