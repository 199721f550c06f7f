// Umbrella header of segue::weights: phase → W(s) models, their network and their JSON form.
#pragma once

#include "segue/weights/diagonal_weights.hpp"
#include "segue/weights/full_weights.hpp"
#include "segue/weights/mlp.hpp"
#include "segue/weights/random.hpp"
#include "segue/weights/weight_model.hpp"
