#pragma once
// A8 (method §4.3.2): cyclic-coordinate-descent IK (CCDIK, the paper's ref. [30])
// with ROM constraints, to turn the initial posture F_i (the reference's posture at
// the next initial contact, phi = 1) into the target posture F_t for the stride w'.
//
// A serial chain of 1-DOF revolute joints (a 3-DOF hip is three joints with zero
// offsets). Frame of joint i: T_i = T_{i-1} Trans(offset_i) Rot(axis_i, theta_i),
// T_{-1} = base; end effector = T_{n-1} end_offset. Each iteration sweeps the joints
// from the last to the first; joint i turns by the angle that best aligns (end - p_i)
// with (target - p_i) in the plane normal to its axis, clamped to [min, max] and to
// max_step. Stops when |end - target| <= tolerance (converged) or after
// max_iterations, or when an iteration no longer improves the error (stalled).
// Non-convergence is a result field, never an exception.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "asiswalk/gait/synth_common.hpp"

namespace asiswalk::gait {

struct CcdJoint {
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // metres, origin in the parent's frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();   // rotation axis in the joint frame (unit)
  double min_angle = -kPi;  // radians, ROM lower limit
  double max_angle = kPi;   // radians, ROM upper limit
};

struct CcdChain {
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d base_rotation = Eigen::Matrix3d::Identity();
  std::vector<CcdJoint> joints;
  Eigen::Vector3d end_offset = Eigen::Vector3d::Zero();  // in the last joint's frame
};

struct CcdIkOptions {
  std::size_t max_iterations = 200;  // sweeps over the chain (>= 1)
  double tolerance = 0.001;          // metres: converged when the end is this close (> 0)
  double max_step_deg = 30.0;        // degrees, largest turn of one joint per visit (> 0)
  double stall_improvement = 1e-9;   // metres: an iteration improving less than this stops
};

struct CcdIkResult {
  std::vector<double> angles;   // J, radians, within [min, max]
  Eigen::Vector3d end_position = Eigen::Vector3d::Zero();
  double error = 0.0;           // |end - target|, metres
  std::size_t iterations = 0;
  bool converged = false;       // error <= tolerance
  bool initial_clamped = false; // the initial angles were outside the ROM and were clamped
};

// Joint positions (J x 3, world) and the end effector for the given angles.
Eigen::Vector3d ccd_forward_kinematics(const CcdChain& chain, ConstDoubles angles,
                                       std::vector<Eigen::Vector3d>* joint_positions = nullptr);

// initial_angles: J radians (F_i). Throws ParameterError on an empty chain, a zero
// axis, inverted limits, non-finite input or bad options.
CcdIkResult solve_ccd_ik(const CcdChain& chain, ConstDoubles initial_angles,
                         const Eigen::Vector3d& target, const CcdIkOptions& options = {});

}  // namespace asiswalk::gait
