#include "StructureModel.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace icedem {

StructureModel::StructureModel(const Eigen::MatrixXd &M, const Eigen::MatrixXd &C, const Eigen::MatrixXd &K,
                               const Eigen::MatrixXd &B, const Eigen::MatrixXd &S, double dt)
    : M_(M), C_(C), K_(K), B_(B), S_(S), dt_(dt) {
  const Eigen::Index n = M.rows();
  q_ = Eigen::VectorXd::Zero(n);
  v_ = Eigen::VectorXd::Zero(n);
  a_ = Eigen::VectorXd::Zero(n);
  // Newmark, beta = 1/4, gamma = 1/2: (K + 2/dt C + 4/dt^2 M) q_{n+1} = f_{n+1} + M (...) + C (...).
  effective_.compute(K_ + (2.0 / dt_) * C_ + (4.0 / (dt_ * dt_)) * M_);
}

StructureModel StructureModel::singleMass(double mass, double dampingRatio, double stiffness, double dt) {
  return legs({0.0}, {0.0}, "separate", mass, dampingRatio, stiffness, dt);
}

StructureModel StructureModel::legs(const std::vector<double> &dx, const std::vector<double> &dy,
                                    const std::string &coupling, double mass, double dampingRatio, double stiffness,
                                    double dt) {
  const int L = int(dx.size());
  if (L < 1 || dy.size() != dx.size())
    throw std::invalid_argument("StructureModel::legs: one (dx, dy) per leg, at least one leg");
  const double c1 = 2.0 * dampingRatio * std::sqrt(stiffness * mass);
  if (coupling == "separate" || L == 1) {
    const int n = 2 * L;
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, 3 * L), S = Eigen::MatrixXd::Zero(3, n);
    for (int k = 0; k < L; ++k) {
      B(2 * k, 3 * k) = 1.0;
      B(2 * k + 1, 3 * k + 1) = 1.0;
      S(0, 2 * k) = 1.0;
      S(1, 2 * k + 1) = 1.0;
    }
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    return StructureModel(I * mass, I * c1, I * stiffness, B, S, dt);
  }
  if (coupling != "deck")
    throw std::invalid_argument("StructureModel::legs: coupling '" + coupling + "'; allowed: separate, deck");
  double cx = 0.0, cy = 0.0;
  for (int k = 0; k < L; ++k) {
    cx += dx[k] / L;
    cy += dy[k] / L;
  }
  double r2 = 0.0;
  for (int k = 0; k < L; ++k)
    r2 += (dx[k] - cx) * (dx[k] - cx) + (dy[k] - cy) * (dy[k] - cy);
  if (!(r2 > 0.0))
    throw std::invalid_argument("StructureModel::legs: a deck needs legs apart from their centroid");
  // dofs: x, y of the centroid and the turn theta about z; a leg at r from the centroid moves by
  // (-r_y theta, r_x theta) and its force (fx, fy) turns the deck by r_x fy - r_y fx.
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(3, 3 * L), S = Eigen::MatrixXd::Zero(3, 3);
  for (int k = 0; k < L; ++k) {
    B(0, 3 * k) = 1.0;
    B(1, 3 * k + 1) = 1.0;
    B(2, 3 * k) = -(dy[k] - cy);
    B(2, 3 * k + 1) = dx[k] - cx;
  }
  S(0, 0) = 1.0;
  S(1, 1) = 1.0;
  const Eigen::Vector3d m(L * mass, L * mass, mass * r2), kk(L * stiffness, L * stiffness, stiffness * r2);
  Eigen::Vector3d c;
  for (int i = 0; i < 3; ++i)
    c[i] = 2.0 * dampingRatio * std::sqrt(kk[i] * m[i]);
  return StructureModel(m.asDiagonal(), c.asDiagonal(), kk.asDiagonal(), B, S, dt);
}

void StructureModel::setState(const Eigen::VectorXd &q, const Eigen::VectorXd &v) {
  q_ = q;
  v_ = v;
  // Consistent acceleration at rest of external force: M a = -C v - K q.
  a_ = M_.ldlt().solve(-C_ * v_ - K_ * q_);
}

void StructureModel::step(const Eigen::VectorXd &force) {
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
