// The blend problem's structure, composed automatically from what the skills declare and what the
// task binds them to (docs/method.md §1–2, eq. 3–4). Nothing here is ever written by hand in a
// manifest.
//
//   z  stacks every skill's channels in skill order, each channel in tangent coordinates;
//   y  has one decision variable block per quantity (the shared-variable merge, eq. 4): z = E y;
//   P  holds the equivalent equality rows z_a − z_first = 0 for every extra channel on a quantity;
//   Π  = I − Pᵀ(PPᵀ)⁻¹P is the projector of the KKT loss (eq. 6).
// E and P are sparse (one and two entries per row); Π is never stored: Π = E(EᵀE)⁻¹Eᵀ replaces each
// z entry by the mean of the entries that copy the same component of y (project()). Everything the
// layout holds is linear in n_z (a task of thousands of skills on one quantity).
#pragma once

#include "segue/geometry/manifold.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <stdexcept>
#include <string>
#include <vector>

namespace segue {

enum class Level { target = 1, velocity = 2 };

// A quantity of the task: a value of the robot (e.g. "arm.wrist.position") that skills drive.
struct QuantitySpec {
   std::string name;
   Geometry    geometry = Geometry::euclidean;
   int         dim = 0; // ambient dimension of its value
};

// One output channel of a skill and the quantity it is bound to.
struct ChannelSpec {
   std::string name;
   Geometry    geometry = Geometry::euclidean;
   int         dim = 0;
   Level       level = Level::target;
   std::string quantity; // name of a QuantitySpec
};

struct SkillSpec {
   std::string              name;
   std::vector<ChannelSpec> channels;
   int                      group = -1; // explicit softmax group, or −1: default grouping
};

// Thrown by compose() with a message that names the skill, channel and quantity at fault.
struct CompositionError : std::invalid_argument {
   using std::invalid_argument::invalid_argument;
};

struct BlendLayout {
   struct Quantity {
      std::string      name;
      Geometry         geometry;
      int              dim;
      int              tangent_dim;
      int              y_offset;
      std::vector<int> channels; // indices into `channels`, in z order
   };
   struct Channel {
      int   skill;
      int   quantity;
      Level level;
      int   dim;           // ambient dimension (state values read, target values written)
      int   tangent_dim;   // width of its block in z
      int   z_offset;      // position in z
      int   state_offset;  // position in the skill's state vector (ambient values)
      int   output_offset; // position in the skill's output vector
      int   output_size;   // dim for target level, tangent size for velocity level
   };
   struct Skill {
      std::string      name;
      int              z_offset;
      int              z_dim;
      int              group;
      int              state_size;
      int              output_size;
      std::vector<int> channels;
   };

   std::vector<Quantity>         quantities;
   std::vector<Skill>            skills;
   std::vector<Channel>          channels;
   std::vector<std::vector<int>> groups; // skill indices of each softmax group
   int                           n_z = 0;
   int                           n_y = 0;
   std::vector<int>              y_of_z; // n_z: the component of y that each z entry copies
   Eigen::SparseMatrix<double>   E;      // n_z × n_y, one 1 per row
   Eigen::SparseMatrix<double>   P;      // (n_z − n_y) × n_z, a 1 and a −1 per row

   int quantity_index(const std::string &name) const; // −1 when absent
   int skill_index(const std::string &name) const;    // −1 when absent

   // out = Π u in O(n_z), without allocating: each z entry becomes the mean (Σ u_b / n, summed in z
   // order) of the n entries that copy its component of y. out may alias u. [realtime]
   void project(const Eigen::Ref<const Eigen::VectorXd> &u,
                Eigen::Ref<Eigen::VectorXd>              out) const noexcept;
   // Π as a dense n_z × n_z matrix (entry (a, b) = 1/n when z_a and z_b copy one component of y, n
   // copies; 0 otherwise), for code that multiplies by it on small tasks (the trainer): quadratic
   // in n_z, never built by compose().
   Eigen::MatrixXd dense_projector() const;
};

// Size of a velocity-level channel's output: the tangent dimension of its geometry.
int output_size(Geometry geometry, int dim, Level level) noexcept;

// Builds the layout. Default groups: connected components of skills linked by shared quantities
// (docs/method.md §3); skills with an explicit group are grouped by it instead. Throws
// CompositionError on an unknown quantity, a geometry or dimension mismatch, a quantity bound twice
// by one skill, a skill with no channel, or a quantity no skill drives.
BlendLayout compose(const std::vector<QuantitySpec> &quantities,
                    const std::vector<SkillSpec>    &skills);

// The per-step displacement a skill output asks for, in tangent coordinates (the blend's unit, used
// alike by the trainer's samples and the executor's step):
// target level K·Log_ξ(ξ̂), velocity level dt·v.
void desired_displacement(const BlendLayout::Channel              &channel,
                          Geometry                                 geometry,
                          const Eigen::Ref<const Eigen::VectorXd> &current,
                          const Eigen::Ref<const Eigen::VectorXd> &output,
                          double                                   gain,
                          double                                   dt,
                          Eigen::Ref<Eigen::VectorXd>              out) noexcept; // [realtime]

} // namespace segue
