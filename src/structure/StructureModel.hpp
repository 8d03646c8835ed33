#pragma once
/// \brief Structural dynamics of the body the ice loads: a general linear model
/// M q'' + C q' + K q = B f (Eigen), advanced by Newmark's average-acceleration rule
/// (unconditionally stable, no numerical damping). f holds the ice force (fx, fy, fz) on each leg
/// of the structure in turn. The paper's single mass has one degree of freedom per horizontal
/// axis; a jacket's legs are either such masses each on its own spring, or one rigid deck that
/// translates and turns about the vertical.
#include <Eigen/Dense>

#include <string>
#include <vector>

namespace icedem {

class StructureModel {
public:
  /// \param B maps the ice forces (fx, fy, fz of each leg: 3 columns a leg) to generalised
  /// forces (rows: dofs); S maps the generalised spring and damper forces to the force the
  /// structure puts on its ground or carriage (3 rows: x, y, z).
  StructureModel(const Eigen::MatrixXd &M, const Eigen::MatrixXd &C, const Eigen::MatrixXd &K, const Eigen::MatrixXd &B,
                 const Eigen::MatrixXd &S, double dt);

  /// \brief The paper's model: mass M, damping ratio xi, stiffness K on each of x and y
  /// (C = 2 xi sqrt(K M)); z is rigid.
  static StructureModel singleMass(double mass, double dampingRatio, double stiffness, double dt);
  /// \brief The legs of a jacket at (dx, dy) from its reference point. "separate": each leg is
  /// the single mass above on its own spring (2 dofs a leg). "deck": the legs are one rigid body
  /// of mass L M that translates on L springs K and turns about the vertical through the legs'
  /// centroid (moment of inertia M sum r^2, torsional stiffness K sum r^2, r a leg's distance
  /// from the centroid); each mode damped at xi. One leg of either is singleMass.
  static StructureModel legs(const std::vector<double> &dx, const std::vector<double> &dy, const std::string &coupling,
                             double mass, double dampingRatio, double stiffness, double dt);

  int legCount() const { return int(B_.cols() / 3); }
  /// Advances one step under the ice forces f (3 a leg) at the end of the step.
  void step(const Eigen::VectorXd &force);
  /// Displacement, velocity and acceleration of each leg along x, y, z (B^T q: 3 a leg).
  Eigen::VectorXd displacement() const { return B_.transpose() * q_; }
  Eigen::VectorXd velocity() const { return B_.transpose() * v_; }
  Eigen::VectorXd acceleration() const { return B_.transpose() * a_; }
  /// Force that the springs and dampers carry to the ground or carriage, S (C q' + K q): for the
  /// single mass, what a dynamometer between carriage and model measures; for a jacket, the
  /// whole structure's.
  Eigen::Vector3d supportForce() const { return S_ * (C_ * v_ + K_ * q_); }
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
  Eigen::MatrixXd M_, C_, K_, B_, S_;
  Eigen::VectorXd q_, v_, a_;
  double dt_;
  Eigen::LDLT<Eigen::MatrixXd> effective_;
};

} // namespace icedem
