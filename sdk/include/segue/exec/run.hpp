// Simulating a whole task with the executor (not real-time): the caller of `segue run` and of
// tests.
#pragma once

#include "segue/exec/executor.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace segue::exec {

struct RunOptions {
   int steps = 400;     // N: phase s_t = t / (N − 1), time t·dt
   int extra_steps = 0; // steps after the N at s = 1 (e.g. to let the robot settle)
};

// Rows are steps t = 0 .. completed − 1 (q and values have one more row: the state after the last
// step). q row t is the state the step measured, q row t + 1 = q_t + q̇_t·dt; so the demonstration
// CSV's q at step t (the state after it) is row t + 1 here.
struct Trajectory {
   Eigen::VectorXd phase;         // completed
   Eigen::VectorXd time;          // completed
   Eigen::MatrixXd q;             // (completed + 1) × dof
   Eigen::MatrixXd qdot;          // completed × dof
   Eigen::MatrixXd values;        // (completed + 1) × value size, at each row of q
   Eigen::MatrixXd skill_weights; // completed × skills
   int             completed = 0; // steps that ran without a fault
   StepStatus      status;        // ok, or the fault that stopped the run (its step = completed)
   std::string     message;       // copy of status.message
   std::vector<Exclusion>
       exclusions; // skills excluded during the run (the run went on without them)
};

// Resets the executor (prepare() if needed), then steps from q0 until N + extra steps or a fault.
Trajectory
run(Executor &executor, const Eigen::Ref<const Eigen::VectorXd> &q0, const RunOptions &options);

} // namespace segue::exec
