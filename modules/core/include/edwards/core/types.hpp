#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace edwards {

using vec3 = Eigen::Vector3d;
// Structure of arrays: one column per grain, so a grain's three components are contiguous
// and a sweep over all grains is a single linear pass.
using coords = Eigen::Matrix3Xd;
using images = Eigen::Matrix<int, 3, Eigen::Dynamic>;

}  // namespace edwards
