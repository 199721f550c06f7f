// The task map: the value of every task quantity at q and its Jacobian in tangent coordinates,
// stacked the way the executor's joint-space QP needs them (docs/method.md §2, eq. 5).
//
//   position     of a frame: euclidean, dim = workspace_dim (2 planar, 3 spatial)
//   orientation  of a frame: planar unit_vector (cos θ, sin θ), dim 2, tangent 1 (θ);
//                spatial unit_quaternion (w, x, y, z), dim 4, tangent 3
//   joints       a list of joint names: euclidean, dim = the list's length, Jacobian = selection
//   rows
#pragma once

#include "segue/geometry/manifold.hpp"
#include "segue/robot/model.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace segue::robot {

enum class BindingKind { position = 1, orientation = 2, joints = 3 };
std::string_view to_string(BindingKind kind) noexcept;

// What a quantity is on the robot.
struct QuantityBinding {
   BindingKind              kind = BindingKind::position;
   std::string              frame;  // position, orientation
   std::vector<std::string> joints; // joints
};

struct TaskQuantity {
   std::string     name;
   Geometry        geometry = Geometry::euclidean;
   int             dim = 0;
   QuantityBinding binding;
};

class TaskMap {
 public:
   struct Entry {
      std::string      name;
      BindingKind      kind;
      Geometry         geometry;
      int              dim;            // ambient size of the value
      int              tangent_dim;    // rows of the Jacobian
      int              value_offset;   // in values()
      int              tangent_offset; // row in jacobian()
      int              frame;          // position, orientation; −1 for joints
      std::vector<int> joints;         // joints: their indices in q
   };

   // Allocates everything. Throws ModelError "quantity 'name': ..." on an unknown frame or joint,
   // or a geometry/dimension that does not match the binding (e.g. a planar position must be
   // euclidean 2).
   TaskMap(std::shared_ptr<const RobotModel> model, std::vector<TaskQuantity> quantities);
   TaskMap(TaskMap &&) noexcept = default;
   TaskMap &operator=(TaskMap &&) noexcept = default;

   // Forward kinematics at q (size dof), then every value and Jacobian. [realtime]
   void update(const Eigen::Ref<const Eigen::VectorXd> &q) noexcept;

   const RobotModel                        &model() const noexcept { return *model_; }
   const std::shared_ptr<const RobotModel> &model_ptr() const noexcept { return model_; }
   int                                      size() const noexcept { return int(entries_.size()); }
   const Entry &entry(int i) const noexcept { return entries_[std::size_t(i)]; }
   int          value_size() const noexcept { return int(values_.size()); }
   int          tangent_size() const noexcept { return int(jacobian_.rows()); }

   // Every quantity's value, concatenated in quantity order (ambient). Valid after update().
   const Eigen::VectorXd &values() const noexcept { return values_; }
   auto value(int i) const noexcept { return values_.segment(entry(i).value_offset, entry(i).dim); }
   // tangent_size() × dof: every quantity's tangent Jacobian, stacked in quantity order.
   const Eigen::MatrixXd &jacobian() const noexcept { return jacobian_; }
   auto                   jacobian(int i) const noexcept {
                        return jacobian_.middleRows(entry(i).tangent_offset, entry(i).tangent_dim);
   }

 private:
   std::shared_ptr<const RobotModel> model_;
   std::unique_ptr<KinematicsCache>  cache_;
   std::vector<Entry>                entries_;
   Eigen::VectorXd                   values_;
   Eigen::MatrixXd                   jacobian_;
};

} // namespace segue::robot
