// An axis-aligned box, the region a shape is digitized in.
#ifndef DLAP_BOUNDING_BOX_H
#define DLAP_BOUNDING_BOX_H

#include <Eigen/Core>

namespace dlap {

struct Bounding_box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();

  bool is_valid() const { return min.allFinite() && max.allFinite() && (min.array() <= max.array()).all(); }
  Eigen::Vector3d extent() const { return max - min; }
};

}  // namespace dlap

#endif
