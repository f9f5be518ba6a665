#pragma once
// Ceres cost functors of the back end (paper Sec. 3.3). Poses are (translation, quaternion)
// parameter blocks: world_from_body = (t, q), q in Eigen's (x, y, z, w) order with
// ceres::EigenQuaternionManifold (tangent = rotation vector, left-multiplied: q' = exp(d) q).

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ceres/rotation.h>

namespace sss::slam {

// (|p_s| - r) / sigma_r and p_s.x / (r alpha): the whitened keypoint measurement residual.
template <class T>
void KeypointResidual(const Eigen::Matrix<T, 3, 1>& p_s, double range_m, double sigma_range_m, double sigma_plane_m,
                      T* residual) {
  residual[0] = (p_s.norm() - T(range_m)) / T(sigma_range_m);
  residual[1] = p_s.x() / T(sigma_plane_m);
}

// The keypoint measurement model (paper eqs. 1-3): a landmark x_o in the world seen by the sonar
// of a ping at slant range r, in the across-track plane x_s = 0. The residual is
//   ( (|p_s| - r) / sigma_r,  p_s.x / (r alpha) ),  p_s = T_bs^-1 T_ob^-1 x_o,
// i.e. whitened by the paper's covariance diag(sigma_r^2, r^2 alpha^2) (eq. 6).
// `body_from_ping` = the DR motion from the pose variable's ping to the ping that saw the
// keypoint (identity when they are the same ping), then the lever arm to the sensor.
struct KeypointMeasurementCost {
  KeypointMeasurementCost(const Eigen::Isometry3d& variable_from_sensor, double slant_range_m, double sigma_range_m,
                          double beam_width_rad)
      : variable_from_sensor_(variable_from_sensor),
        range_m_(slant_range_m),
        sigma_range_m_(sigma_range_m),
        sigma_plane_m_(std::max(slant_range_m * beam_width_rad, 1e-6)) {}

  template <class T>
  bool operator()(const T* translation, const T* quaternion, const T* landmark, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(translation);
    const Eigen::Map<const Eigen::Quaternion<T>> q(quaternion);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> x(landmark);
    // Landmark in the pose variable's body frame, then in the sensor frame of the keypoint's ping.
    const Eigen::Matrix<T, 3, 1> p_body = q.conjugate() * (x - t);
    const Eigen::Matrix<T, 3, 3> r_vs = variable_from_sensor_.linear().cast<T>();
    const Eigen::Matrix<T, 3, 1> t_vs = variable_from_sensor_.translation().cast<T>();
    KeypointResidual<T>(r_vs.transpose() * (p_body - t_vs), range_m_, sigma_range_m_, sigma_plane_m_, residual);
    return true;
  }

 private:
  Eigen::Isometry3d variable_from_sensor_;
  double range_m_, sigma_range_m_, sigma_plane_m_;
};

// The same measurement from a ping whose sensor pose is known and fixed: only the landmark varies.
struct FixedPoseKeypointCost {
  FixedPoseKeypointCost(const Eigen::Isometry3d& world_from_sensor, double slant_range_m, double sigma_range_m,
                        double beam_width_rad)
      : sensor_from_world_(world_from_sensor.inverse()),
        range_m_(slant_range_m),
        sigma_range_m_(sigma_range_m),
        sigma_plane_m_(std::max(slant_range_m * beam_width_rad, 1e-6)) {}

  template <class T>
  bool operator()(const T* landmark, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> x(landmark);
    const Eigen::Matrix<T, 3, 1> p_s =
        sensor_from_world_.linear().cast<T>() * x + sensor_from_world_.translation().cast<T>();
    KeypointResidual<T>(p_s, range_m_, sigma_range_m_, sigma_plane_m_, residual);
    return true;
  }

 private:
  Eigen::Isometry3d sensor_from_world_;
  double range_m_, sigma_range_m_, sigma_plane_m_;
};

// The relative pose of the two-ping problem (paper eq. 4) as 6 Euclidean parameters around the
// DR relative pose: a_from_b = (t, exp(omega) q_dr), t in a's frame, omega a rotation vector.
template <class T>
Eigen::Matrix<T, 3, 3> RelativeRotation(const T* omega, const Eigen::Quaterniond& q_dr) {
  T q_omega[4];  // w, x, y, z
  ceres::AngleAxisToQuaternion(omega, q_omega);
  const Eigen::Quaternion<T> q(q_omega[0], q_omega[1], q_omega[2], q_omega[3]);
  return (q * q_dr.cast<T>()).toRotationMatrix();
}

// A keypoint seen from swath b's side of the two-ping problem: world_from_b = world_from_a *
// a_from_b(t, omega); `b_from_sensor` = DR motion from ping b to the keypoint's ping, then the
// lever arm.
struct RelativeKeypointCost {
  RelativeKeypointCost(const Eigen::Isometry3d& world_from_a, const Eigen::Quaterniond& q_dr,
                       const Eigen::Isometry3d& b_from_sensor, double slant_range_m, double sigma_range_m,
                       double beam_width_rad)
      : a_from_world_(world_from_a.inverse()),
        q_dr_(q_dr),
        b_from_sensor_(b_from_sensor),
        range_m_(slant_range_m),
        sigma_range_m_(sigma_range_m),
        sigma_plane_m_(std::max(slant_range_m * beam_width_rad, 1e-6)) {}

  template <class T>
  bool operator()(const T* t, const T* omega, const T* landmark, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_ab(t), x(landmark);
    const Eigen::Matrix<T, 3, 3> r_ab = RelativeRotation(omega, q_dr_);
    const Eigen::Matrix<T, 3, 1> p_a = a_from_world_.linear().cast<T>() * x + a_from_world_.translation().cast<T>();
    const Eigen::Matrix<T, 3, 1> p_b = r_ab.transpose() * (p_a - t_ab);
    const Eigen::Matrix<T, 3, 1> p_s =
        b_from_sensor_.linear().cast<T>().transpose() * (p_b - b_from_sensor_.translation().cast<T>());
    KeypointResidual<T>(p_s, range_m_, sigma_range_m_, sigma_plane_m_, residual);
    return true;
  }

 private:
  Eigen::Isometry3d a_from_world_;
  Eigen::Quaterniond q_dr_;
  Eigen::Isometry3d b_from_sensor_;
  double range_m_, sigma_range_m_, sigma_plane_m_;
};

// The odometry term of the two-ping problem: the relative pose stays near the DR one,
// ((t - t_dr) / sigma_t, omega / sigma_rot), per axis.
struct RelativePosePriorCost {
  RelativePosePriorCost(const Eigen::Vector3d& t_dr, const Eigen::Vector3d& sigma_t_m, const Eigen::Vector3d& sigma_rot_rad)
      : t_dr_(t_dr), sigma_t_(sigma_t_m), sigma_rot_(sigma_rot_rad) {}
  template <class T>
  bool operator()(const T* t, const T* omega, T* residual) const {
    for (int i = 0; i < 3; ++i) {
      residual[i] = (t[i] - T(t_dr_[i])) / T(sigma_t_[i]);
      residual[3 + i] = omega[i] / T(sigma_rot_[i]);
    }
    return true;
  }

 private:
  Eigen::Vector3d t_dr_, sigma_t_, sigma_rot_;
};

// The 6-D error between an estimated relative pose a_from_b (from two pose blocks) and a
// measured one (t_meas, q_meas): (translation difference in a's frame, rotation vector of
// q_est q_meas^-1), whitened by `sqrt_information`.
template <class T>
void WhitenedRelativePoseError(const T* ta, const T* qa, const T* tb, const T* qb,
                               const Eigen::Matrix<T, 3, 1>& t_meas, const Eigen::Quaterniond& q_meas,
                               const Eigen::Matrix<double, 6, 6>& sqrt_information, T* residual) {
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_a(ta), t_b(tb);
  const Eigen::Map<const Eigen::Quaternion<T>> q_a(qa), q_b(qb);
  Eigen::Matrix<T, 6, 1> e;
  e.template head<3>() = q_a.conjugate() * (t_b - t_a) - t_meas;
  const Eigen::Quaternion<T> dq = (q_a.conjugate() * q_b) * q_meas.cast<T>().conjugate();
  // Rotation vector of dq, taking the short way round; 2 vec(dq) near identity.
  const T sign = dq.w() < T(0) ? T(-1) : T(1);
  e.template tail<3>() = T(2) * sign * dq.vec();
  Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
  r = sqrt_information.cast<T>() * e;
}

// WhitenedRelativePoseError as a cost (`sqrt_information`: 6x6, upper triangular or any L with
// L^T L = information).
struct RelativePoseCost {
  RelativePoseCost(const Eigen::Isometry3d& measured_a_from_b, const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : t_meas_(measured_a_from_b.translation()),
        q_meas_(Eigen::Quaterniond(measured_a_from_b.linear()).normalized()),
        sqrt_information_(sqrt_information) {}

  template <class T>
  bool operator()(const T* ta, const T* qa, const T* tb, const T* qb, T* residual) const {
    WhitenedRelativePoseError(ta, qa, tb, qb, Eigen::Matrix<T, 3, 1>(t_meas_.cast<T>()), q_meas_, sqrt_information_,
                              residual);
    return true;
  }

 private:
  Eigen::Vector3d t_meas_;
  Eigen::Quaterniond q_meas_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

// RelativePoseCost between two pings that are not graph poses: ping i sits at a fixed offset
// O_i (its DR motion from the graph pose it hangs on, a), so T_i = T_a O_i, and likewise j on b.
struct OffsetRelativePoseCost {
  OffsetRelativePoseCost(const Eigen::Isometry3d& a_from_i, const Eigen::Isometry3d& b_from_j,
                         const Eigen::Isometry3d& measured_i_from_j, const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : t_ai_(a_from_i.translation()),
        q_ai_(Eigen::Quaterniond(a_from_i.linear()).normalized()),
        t_bj_(b_from_j.translation()),
        q_bj_(Eigen::Quaterniond(b_from_j.linear()).normalized()),
        t_meas_(measured_i_from_j.translation()),
        q_meas_(Eigen::Quaterniond(measured_i_from_j.linear()).normalized()),
        sqrt_information_(sqrt_information) {}

  template <class T>
  bool operator()(const T* ta, const T* qa, const T* tb, const T* qb, T* residual) const {
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_a(ta), t_b(tb);
    const Eigen::Map<const Eigen::Quaternion<T>> q_a(qa), q_b(qb);
    const Eigen::Matrix<T, 3, 1> t_i = t_a + q_a * t_ai_.cast<T>(), t_j = t_b + q_b * t_bj_.cast<T>();
    const Eigen::Quaternion<T> q_i = q_a * q_ai_.cast<T>(), q_j = q_b * q_bj_.cast<T>();
    WhitenedRelativePoseError(t_i.data(), q_i.coeffs().data(), t_j.data(), q_j.coeffs().data(),
                              Eigen::Matrix<T, 3, 1>(t_meas_.cast<T>()), q_meas_, sqrt_information_, residual);
    return true;
  }

 private:
  Eigen::Vector3d t_ai_;
  Eigen::Quaterniond q_ai_;
  Eigen::Vector3d t_bj_;
  Eigen::Quaterniond q_bj_;
  Eigen::Vector3d t_meas_;
  Eigen::Quaterniond q_meas_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

// The odometry between two consecutive pings with the DR's calibration errors as variables: the
// DR's horizontal motion is the truth's x (1 + k) (a body-frame speed-scale error, the DVL's)
// plus a world-frame velocity error v_w (north, east, m/s) x the time step dt (a slowly varying
// drift; without it the scale would have to explain the drift's line-spacing errors too). The
// true step in a's frame is therefore (t_dr - R_a^T v_w dt) / (1 + k) horizontally. Error as
// RelativePoseCost, with that in place of the measured translation.
struct CalibratedOdometryCost {
  CalibratedOdometryCost(const Eigen::Isometry3d& measured_a_from_b, double dt_s,
                         const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : t_meas_(measured_a_from_b.translation()),
        q_meas_(Eigen::Quaterniond(measured_a_from_b.linear()).normalized()),
        dt_s_(dt_s),
        sqrt_information_(sqrt_information) {}

  template <class T>
  bool operator()(const T* ta, const T* qa, const T* tb, const T* qb, const T* scale_error, const T* world_velocity,
                  T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_a(qa);
    const Eigen::Matrix<T, 3, 1> drift_world(world_velocity[0] * T(dt_s_), world_velocity[1] * T(dt_s_), T(0));
    const Eigen::Matrix<T, 3, 1> drift_a = q_a.conjugate() * drift_world;
    Eigen::Matrix<T, 3, 1> t_true = t_meas_.cast<T>();
    t_true.template head<2>() = (t_true.template head<2>() - drift_a.template head<2>()) / (T(1) + scale_error[0]);
    WhitenedRelativePoseError(ta, qa, tb, qb, t_true, q_meas_, sqrt_information_, residual);
    return true;
  }

 private:
  Eigen::Vector3d t_meas_;
  Eigen::Quaterniond q_meas_;
  double dt_s_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

// A zero-mean Gaussian prior on an N-vector variable with one sigma per axis: x / sigma.
template <int N>
struct ZeroMeanPriorCost {
  explicit ZeroMeanPriorCost(double sigma) : sigma_(sigma) {}
  template <class T>
  bool operator()(const T* x, T* residual) const {
    for (int k = 0; k < N; ++k) residual[k] = x[k] / T(sigma_);
    return true;
  }

 private:
  double sigma_;
};

// A prior on one pose block: (t - t0, rotation vector of q q0^-1), whitened.
struct PosePriorCost {
  PosePriorCost(const Eigen::Isometry3d& pose, const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : relative_(pose, sqrt_information) {}
  template <class T>
  bool operator()(const T* t, const T* q, T* residual) const {
    // The prior is the relative pose from the world origin (identity) to the block.
    const T origin_t[3] = {T(0), T(0), T(0)};
    const T origin_q[4] = {T(0), T(0), T(0), T(1)};
    return relative_(origin_t, origin_q, t, q, residual);
  }

 private:
  RelativePoseCost relative_;
};

// An absolute horizontal position fix at a time between two consecutive pings a and b: the
// body position interpolated linearly, (1 - alpha) t_a + alpha t_b, against the fix (world
// north, east), whitened by the fix's sigma per axis.
struct PositionFixCost {
  PositionFixCost(const Eigen::Vector2d& fix_north_east_m, double alpha, double sigma_m)
      : fix_(fix_north_east_m), alpha_(alpha), sigma_m_(sigma_m) {}
  template <class T>
  bool operator()(const T* ta, const T* tb, T* residual) const {
    for (int k = 0; k < 2; ++k)
      residual[k] = ((T(1.0 - alpha_)) * ta[k] + T(alpha_) * tb[k] - T(fix_[k])) / T(sigma_m_);
    return true;
  }

 private:
  Eigen::Vector2d fix_;
  double alpha_, sigma_m_;
};

// The yaw (ZYX, from north towards east) of a world_from_body quaternion.
template <class T>
T YawOf(const Eigen::Quaternion<T>& q) {
  using std::atan2;
  return atan2(T(2) * (q.w() * q.z() + q.x() * q.y()), T(1) - T(2) * (q.y() * q.y() + q.z() * q.z()));
}

// The INS heading as an absolute measurement with a constant bias b: logged yaw = true yaw + b
// + error. Residual: the wrapped difference yaw(q) + b - logged yaw, over sigma.
struct HeadingCost {
  HeadingCost(double logged_yaw_rad, double sigma_rad) : logged_yaw_(logged_yaw_rad), sigma_rad_(sigma_rad) {}
  template <class T>
  bool operator()(const T* q, const T* bias, T* residual) const {
    using std::atan2;
    using std::cos;
    using std::sin;
    const Eigen::Map<const Eigen::Quaternion<T>> quaternion(q);
    const T e = YawOf(Eigen::Quaternion<T>(quaternion)) + bias[0] - T(logged_yaw_);
    residual[0] = atan2(sin(e), cos(e)) / T(sigma_rad_);
    return true;
  }

 private:
  double logged_yaw_, sigma_rad_;
};

// A prior on the depth, roll and pitch of one pose block (what a pressure sensor and gravity
// measure absolutely): (z - z0, world x and y components of the rotation vector of q q0^-1),
// each over its sigma. North, east and yaw stay free (fixes and the heading decide them).
struct DepthAttitudePriorCost {
  DepthAttitudePriorCost(const Eigen::Isometry3d& pose, double sigma_m, double sigma_rad)
      : z_(pose.translation().z()), q0_(Eigen::Quaterniond(pose.linear()).normalized()), sigma_m_(sigma_m),
        sigma_rad_(sigma_rad) {}
  template <class T>
  bool operator()(const T* t, const T* q, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> quaternion(q);
    const Eigen::Quaternion<T> dq = Eigen::Quaternion<T>(quaternion) * q0_.cast<T>().conjugate();
    const T sign = dq.w() < T(0) ? T(-1) : T(1);
    residual[0] = (t[2] - T(z_)) / T(sigma_m_);
    residual[1] = T(2) * sign * dq.x() / T(sigma_rad_);
    residual[2] = T(2) * sign * dq.y() / T(sigma_rad_);
    return true;
  }

 private:
  double z_;
  Eigen::Quaterniond q0_;
  double sigma_m_, sigma_rad_;
};

// A Gaussian prior on one landmark coordinate (the depth prior of paper Sec. 4.4).
struct LandmarkDepthPriorCost {
  LandmarkDepthPriorCost(double depth_m, double sigma_m) : depth_m_(depth_m), sigma_m_(sigma_m) {}
  template <class T>
  bool operator()(const T* landmark, T* residual) const {
    residual[0] = (landmark[2] - T(depth_m_)) / T(sigma_m_);
    return true;
  }

 private:
  double depth_m_, sigma_m_;
};

}  // namespace sss::slam
