/// \file
/// An axis-aligned box, the region a shape is digitized in.
#ifndef DLAP_BOUNDING_BOX_H
#define DLAP_BOUNDING_BOX_H

#include <Eigen/Core>

namespace dlap {

/// An axis-aligned box [min, max] in world coordinates.
struct Bounding_box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  ///< lower corner
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  ///< upper corner

  /// Finite corners and min <= max on every axis.
  bool is_valid() const { return min.allFinite() && max.allFinite() && (min.array() <= max.array()).all(); }
  /// max - min.
  Eigen::Vector3d extent() const { return max - min; }
};

}  // namespace dlap

#endif
