// The task pipeline behind `segue train`, `segue run` and `segue bench`, in one include: train a
// weight model on a task's demonstrations (training.hpp), save and load it as a model file with a
// fingerprint (model_file.hpp), and execute the task (running.hpp).
#pragma once

#include "segue/task/model_file.hpp"
#include "segue/task/running.hpp"
#include "segue/task/training.hpp"
