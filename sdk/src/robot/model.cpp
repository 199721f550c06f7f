#include "segue/robot/model.hpp"

namespace segue::robot {

namespace {

int find(const std::vector<std::string> &names, std::string_view name) noexcept {
   for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name)
         return int(i);
   return -1;
}

} // namespace

int RobotModel::joint_index(std::string_view name) const noexcept {
   return find(joint_names(), name);
}

int RobotModel::frame_index(std::string_view name) const noexcept {
   return find(frame_names(), name);
}

} // namespace segue::robot
