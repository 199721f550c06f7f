// The Segue host API: discover skill plugins, create and evaluate skill instances.
#pragma once

#include <segue/host/errors.hpp>
#include <segue/host/plugin_registry.hpp>
#include <segue/host/skill_info.hpp>
#include <segue/host/skill_instance.hpp>
