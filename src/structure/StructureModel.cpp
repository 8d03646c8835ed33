#include "StructureModel.hpp"

#include <cmath>

namespace icedem {

StructureModel::StructureModel(const Eigen::MatrixXd &M, const Eigen::MatrixXd &C, const Eigen::MatrixXd &K,
                               const Eigen::MatrixXd &B, double dt)
    : M_(M), C_(C), K_(K), B_(B), dt_(dt) {
  const Eigen::Index n = M.rows();
  q_ = Eigen::VectorXd::Zero(n);
  v_ = Eigen::VectorXd::Zero(n);
  a_ = Eigen::VectorXd::Zero(n);
  // Newmark, beta = 1/4, gamma = 1/2: (K + 2/dt C + 4/dt^2 M) q_{n+1} = f_{n+1} + M (...) + C (...).
  effective_.compute(K_ + (2.0 / dt_) * C_ + (4.0 / (dt_ * dt_)) * M_);
}

StructureModel StructureModel::singleMass(double mass, double dampingRatio, double stiffness, double dt) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(2, 2) * mass;
  Eigen::MatrixXd K = Eigen::MatrixXd::Identity(2, 2) * stiffness;
  Eigen::MatrixXd C = Eigen::MatrixXd::Identity(2, 2) * (2.0 * dampingRatio * std::sqrt(stiffness * mass));
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(2, 3);
  B(0, 0) = 1.0;
  B(1, 1) = 1.0;
  return StructureModel(M, C, K, B, dt);
}

void StructureModel::setState(const Eigen::VectorXd &q, const Eigen::VectorXd &v) {
  q_ = q;
  v_ = v;
  // Consistent acceleration at rest of external force: M a = -C v - K q.
  a_ = M_.ldlt().solve(-C_ * v_ - K_ * q_);
}

void StructureModel::step(const Eigen::Vector3d &force) {
  const Eigen::VectorXd f = B_ * force;
  const double h = dt_;
  const Eigen::VectorXd rhs = f + M_ * ((4.0 / (h * h)) * q_ + (4.0 / h) * v_ + a_) + C_ * ((2.0 / h) * q_ + v_);
  const Eigen::VectorXd qNew = effective_.solve(rhs);
  const Eigen::VectorXd vNew = (2.0 / h) * (qNew - q_) - v_;
  const Eigen::VectorXd aNew = (4.0 / (h * h)) * (qNew - q_) - (4.0 / h) * v_ - a_;
  q_ = qNew;
  v_ = vNew;
  a_ = aNew;
}

} // namespace icedem
