#pragma once
/// \brief Structural dynamics of the body the ice loads: a general linear model
/// M q'' + C q' + K q = B f (Eigen), advanced by Newmark's average-acceleration rule
/// (unconditionally stable, no numerical damping). The single-mass model of the paper has one
/// degree of freedom per horizontal axis; a multi-mode jacket model replaces M, C, K and B.
#include <Eigen/Dense>

namespace icedem {

class StructureModel {
public:
  /// \param B maps the ice force (fx, fy, fz) to generalised forces (rows: dofs, 3 columns).
  StructureModel(const Eigen::MatrixXd &M, const Eigen::MatrixXd &C, const Eigen::MatrixXd &K, const Eigen::MatrixXd &B,
                 double dt);

  /// \brief The paper's model: mass M, damping ratio xi, stiffness K on each of x and y
  /// (C = 2 xi sqrt(K M)); z is rigid.
  static StructureModel singleMass(double mass, double dampingRatio, double stiffness, double dt);

  /// Advances one step under the ice force f at the end of the step.
  void step(const Eigen::Vector3d &force);
  /// Body displacement, velocity and acceleration along x, y, z (B^T q).
  Eigen::Vector3d displacement() const { return B_.transpose() * q_; }
  Eigen::Vector3d velocity() const { return B_.transpose() * v_; }
  Eigen::Vector3d acceleration() const { return B_.transpose() * a_; }
  /// Force that the springs and dampers carry to the ground or carriage, B^T (C q' + K q): for
  /// the single mass, what a dynamometer between carriage and model measures.
  Eigen::Vector3d supportForce() const { return B_.transpose() * (C_ * v_ + K_ * q_); }
  const Eigen::VectorXd &q() const { return q_; }
  void setState(const Eigen::VectorXd &q, const Eigen::VectorXd &v);
  /// The whole state as saved (a restart): generalised displacement, velocity, acceleration.
  void restore(const Eigen::VectorXd &q, const Eigen::VectorXd &v, const Eigen::VectorXd &a) {
    q_ = q;
    v_ = v;
    a_ = a;
  }
  const Eigen::VectorXd &qdot() const { return v_; }
  const Eigen::VectorXd &qddot() const { return a_; }

private:
  Eigen::MatrixXd M_, C_, K_, B_;
  Eigen::VectorXd q_, v_, a_;
  double dt_;
  Eigen::LDLT<Eigen::MatrixXd> effective_;
};

} // namespace icedem
