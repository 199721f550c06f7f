// Skills written in Python (segue.Skill, docs/python.md): a subclass's instance behind the skill
// ABI's instance table (segue_skill_t), adopted by the host (host::SkillInstance::adopt) and made
// by the task loader for the manifest skills whose "plugin" is the class's id
// (task::TaskOptions::in_process_skills). Not real-time: every call takes the GIL.
#pragma once

#include <segue/task/task.hpp>

#include <pybind11/pybind11.h>

#include <string>

namespace segue::python {

namespace py = pybind11;

// The factory of the Python skill class `cls` (a subclass of segue.Skill with an `id`); its id in
// `id`. Throws TypeError/ValueError on a class that is no segue.Skill or has a bad id.
task::InProcessSkill python_skill_factory(py::handle cls, std::string &id);

} // namespace segue::python
