// screwkit: common fixed-size Eigen types and the conventions every area shares.
//
// Conventions (written once, kept everywhere):
//   twist  s = [ω; v]  (angular velocity first, then the linear velocity of the point at the origin),
//   wrench W = [M; F]  (moment about the origin first, then force),
//   power  = Wᵀ s = M·ω + F·v,
//   poses are 4×4 homogeneous matrices T_a_b (pose of frame b in frame a), SI units, radians.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace screwkit {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Twist = Vec6;   ///< [ω; v]
using Wrench = Vec6;  ///< [M; F]

/// Largest number of joints a Chain may have; bounds the stack storage of joint-sized results.
inline constexpr int kMaxDof = 24;

/// Joint-space vector (n ≤ kMaxDof) held on the stack: no heap allocation on hot paths.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
/// n×n joint-space matrix (mass matrix and its derivatives) held on the stack.
using JointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof>;
/// 6×n Jacobian (rows [ω; v]) held on the stack.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>;

}  // namespace screwkit
