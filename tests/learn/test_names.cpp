// The names of the learning settings a manifest chooses (weight type, activation, coupling, loss,
// schedule, solver path): each *_from_string reads back what its to_string writes, for every value,
// and refuses any other name.
#include "segue/train/adam.hpp"
#include "segue/train/trainer.hpp"
#include "segue/weights/full_weights.hpp"
#include "segue/weights/mlp.hpp"
#include "segue/weights/weight_model.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

using namespace segue;

TEST_CASE("weight types round-trip through their names; 'baseline' is phase_table's old name") {
   for (const auto type : {weights::WeightType::diagonal, weights::WeightType::full,
                           weights::WeightType::phase_table})
      CHECK(weights::weight_type_from_string(weights::to_string(type)) == type);
   CHECK(std::string(weights::to_string(weights::WeightType::phase_table)) == "phase_table");
   CHECK(weights::weight_type_from_string("baseline") == weights::WeightType::phase_table);
   CHECK_FALSE(weights::weight_type_from_string("Diagonal"));
   CHECK_FALSE(weights::weight_type_from_string(""));
}

TEST_CASE("activations round-trip through their names, with LeakyReLU's slope") {
   for (const auto a : {weights::Activation::identity, weights::Activation::silu,
                        weights::Activation::tanh, weights::Activation::leaky_relu}) {
      double slope = 0.0;
      CHECK(weights::activation_from_string(weights::activation_name(a, 0.25), &slope) == a);
      if (a == weights::Activation::leaky_relu)
         CHECK(slope == 0.25);
   }
   double slope = 0.0;
   CHECK(weights::activation_from_string("leaky_relu", &slope) == weights::Activation::leaky_relu);
   CHECK(slope == 0.01);
   CHECK(weights::activation_from_string("linear") == weights::Activation::identity);
   CHECK_THROWS_WITH(weights::activation_from_string("relu"),
                     "unknown activation 'relu'; expected silu, tanh, leaky_relu(<slope>) or "
                     "identity");
   CHECK_THROWS_WITH(weights::activation_from_string("leaky_relu(x)"),
                     "cannot read the slope of 'leaky_relu(x)'; expected e.g. leaky_relu(0.01)");
   CHECK_THROWS_AS(weights::activation_from_string("leaky_relu0.1"), std::invalid_argument);
}

TEST_CASE("couplings round-trip through their names") {
   for (const auto c : {weights::Coupling::all, weights::Coupling::groups})
      CHECK(weights::coupling_from_string(weights::to_string(c)) == c);
   CHECK_FALSE(weights::coupling_from_string("none"));
}

TEST_CASE("losses, schedules and solver paths round-trip through their names") {
   for (const auto loss : {train::Loss::solution, train::Loss::paper, train::Loss::reference})
      CHECK(train::loss_from_string(train::to_string(loss)) == loss);
   CHECK_FALSE(train::loss_from_string("mse"));
   for (const auto decay : {train::Decay::constant, train::Decay::cosine, train::Decay::step})
      CHECK(train::decay_from_string(train::to_string(decay)) == decay);
   CHECK_FALSE(train::decay_from_string("linear"));
   for (const auto path :
        {train::SolverPath::automatic, train::SolverPath::closed_form, train::SolverPath::qp})
      CHECK(train::solver_path_from_string(train::to_string(path)) == path);
   CHECK(std::string(train::to_string(train::SolverPath::automatic)) == "auto");
   CHECK_FALSE(train::solver_path_from_string("automatic"));
}
