// Opt-in adapters between abi.h row-major 4x4 arrays / correspondences and Eigen types.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "lvo/sdk/abi.h"

namespace lvo::sdk {

/// 16 row-major doubles -> 4x4 matrix.
inline Eigen::Matrix4d to_matrix(const double T[16]) {
  return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T);
}

/// 4x4 matrix -> 16 row-major doubles.
inline void to_array(const Eigen::Matrix4d& M, double T[16]) {
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> out(T);
  out = M;
}

inline Eigen::Vector3d prev_point(const lvo_correspondence_3d& c) { return {c.p_prev[0], c.p_prev[1], c.p_prev[2]}; }
inline Eigen::Vector3d cur_point(const lvo_correspondence_3d& c) { return {c.p_cur[0], c.p_cur[1], c.p_cur[2]}; }

}  // namespace lvo::sdk
