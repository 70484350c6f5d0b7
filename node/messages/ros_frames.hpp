#pragma once
#include <Eigen/Geometry>

namespace hopnav::messages {

// ROS (REP 103) attitudes rotate body FLU (forward-left-up) into world ENU;
// the localiser's rotate body FRD into NED. Both changes of axes are proper
// rotations: ENU -> NED swaps x/y and negates z; FRD -> FLU negates y and z.
inline Eigen::Quaterniond ned_from_enu() {
  Eigen::Matrix3d m;
  m << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return Eigen::Quaterniond(m);
}
inline Eigen::Quaterniond flu_from_frd() { return Eigen::Quaterniond(0, 1, 0, 0); }  // 180 deg about x

inline Eigen::Quaterniond ned_frd_from_enu_flu(const Eigen::Quaterniond& q_enu_flu) {
  return (ned_from_enu() * q_enu_flu * flu_from_frd()).normalized();
}
inline Eigen::Quaterniond enu_flu_from_ned_frd(const Eigen::Quaterniond& q_ned_frd) {
  return (ned_from_enu().conjugate() * q_ned_frd * flu_from_frd().conjugate()).normalized();
}
// Body rates: FLU and FRD differ in the sign of y and z.
inline Eigen::Vector3d flu_to_frd(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

}  // namespace hopnav::messages
