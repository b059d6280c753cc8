#pragma once
/// @file
/// Basic vector and tensor types of the particle code (Eigen fixed-size, templated on dim).

#include <Eigen/Core>
#include <Eigen/LU>

namespace caisson::sph {

/// A point or vector in dim dimensions.
template <int dim>
using Vec = Eigen::Matrix<double, dim, 1>;

/// A dim x dim matrix (velocity gradient, kernel-gradient correction).
template <int dim>
using Mat = Eigen::Matrix<double, dim, dim>;

/// A full 3x3 tensor: stresses and strains keep the out-of-plane component in plane strain.
using Tensor3 = Eigen::Matrix3d;

/// Embeds a dim x dim tensor into 3x3 (zeros out of plane).
template <int dim>
inline Tensor3 embed(const Mat<dim>& m) {
  Tensor3 t = Tensor3::Zero();
  t.template topLeftCorner<dim, dim>() = m;
  return t;
}

} // namespace caisson::sph
