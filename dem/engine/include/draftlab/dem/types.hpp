#pragma once
// Vector types of the DEM engine. SI units throughout (m, s, kg, N, Pa, J).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace draftlab::dem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

// Stable identity of a body (sphere or clump) across the engine's internal reordering.
using BodyId = std::uint32_t;

}  // namespace draftlab::dem
