// What docs/embedding.md's control loop leaves to the reader (check_doc_blocks.py compiles the
// fragment after this file, inside a function): the robot's I/O and a logger.
#pragma once
#include <Eigen/Core>

Eigen::VectorXd                    read_joints();
double                             robot_time();
void                               send_velocity(const Eigen::VectorXd &qdot);
template <typename... Values> void log(const Values &...) {}
