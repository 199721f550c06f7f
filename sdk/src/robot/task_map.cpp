#include "segue/robot/task_map.hpp"

#include <fmt/format.h>

namespace segue::robot {

std::string_view to_string(BindingKind kind) noexcept {
   switch (kind) {
   case BindingKind::position:
      return "position";
   case BindingKind::orientation:
      return "orientation";
   case BindingKind::joints:
      return "joints";
   }
   return "unknown";
}

TaskMap::TaskMap(std::shared_ptr<const RobotModel> model, std::vector<TaskQuantity> quantities)
    : model_(std::move(model)) {
   if (!model_)
      throw ModelError("the task map needs a robot model");
   int value = 0, tangent = 0;
   for (const TaskQuantity &q : quantities) {
      Entry      e{q.name, q.binding.kind, q.geometry, q.dim, 0, value, tangent, -1, {}};
      const auto fail = [&](const std::string &what) {
         return ModelError(fmt::format("quantity '{}' ({} binding): {}", q.name,
                                       to_string(q.binding.kind), what));
      };
      const auto expect = [&](Geometry geometry, int dim) {
         if (q.geometry != geometry || q.dim != dim)
            throw fail(
                fmt::format("this robot gives a {} value of dimension {}, the quantity is declared "
                            "{} of dimension {}",
                            to_string(geometry), dim, to_string(q.geometry), q.dim));
      };
      switch (q.binding.kind) {
      case BindingKind::position:
      case BindingKind::orientation:
         e.frame = model_->frame_index(q.binding.frame);
         if (e.frame < 0) {
            std::string known;
            for (const auto &f : model_->frame_names())
               known += (known.empty() ? "" : ", ") + f;
            throw fail(fmt::format("'{}' is not a frame of the robot (frames: {})", q.binding.frame,
                                   known));
         }
         if (q.binding.kind == BindingKind::position)
            expect(Geometry::euclidean, model_->workspace_dim());
         else
            expect(model_->orientation_geometry(), model_->orientation_dim());
         break;
      case BindingKind::joints:
         if (q.binding.joints.empty())
            throw fail("the joint list is empty");
         for (const std::string &name : q.binding.joints) {
            const int j = model_->joint_index(name);
            if (j < 0) {
               std::string known;
               for (const auto &joint : model_->joint_names())
                  known += (known.empty() ? "" : ", ") + joint;
               throw fail(
                   fmt::format("'{}' is not a joint of the robot (joints: {})", name, known));
            }
            e.joints.push_back(j);
         }
         expect(Geometry::euclidean, int(e.joints.size()));
         break;
      }
      e.tangent_dim = tangent_dim(q.geometry, q.dim);
      value += e.dim;
      tangent += e.tangent_dim;
      entries_.push_back(std::move(e));
   }
   cache_ = model_->make_cache();
   values_ = Eigen::VectorXd::Zero(value);
   jacobian_ = Eigen::MatrixXd::Zero(tangent, model_->dof());
}

void TaskMap::update(const Eigen::Ref<const Eigen::VectorXd> &q) noexcept {
   model_->forward(q, *cache_);
   for (const Entry &e : entries_) {
      auto value = values_.segment(e.value_offset, e.dim);
      auto J = jacobian_.middleRows(e.tangent_offset, e.tangent_dim);
      switch (e.kind) {
      case BindingKind::position:
         model_->frame_position(*cache_, e.frame, value);
         model_->position_jacobian(*cache_, e.frame, J);
         break;
      case BindingKind::orientation:
         model_->frame_orientation(*cache_, e.frame, value);
         model_->orientation_jacobian(*cache_, e.frame, J);
         break;
      case BindingKind::joints:
         J.setZero();
         for (int i = 0; i < e.dim; ++i) {
            value[i] = q[e.joints[std::size_t(i)]];
            J(i, e.joints[std::size_t(i)]) = 1.0;
         }
         break;
      }
   }
}

} // namespace segue::robot
