/// @file control/operational_space.hpp
/// Operational-space control with the dynamically consistent (inertia-weighted) pseudoinverse (Khatib).
#pragma once

#include "common.hpp"
#include "null_space.hpp"

namespace nrplanar {

/// \brief tau = J^T Lambda a + h + B qd + g + N^T tau0, Lambda = (J H^{-1} J^T)^{-1}, Jbar = H^{-1} J^T Lambda,
/// N^T = I - J^T Jbar^T (Khatib 1987).
///
/// a is the bracket of eq. (16). Equivalently qdd = Jbar a + (I - Jbar J) H^{-1} tau0: eq. (16) with the
/// inertia-weighted pseudoinverse Jbar, the one that minimises the kinetic-energy norm qdd^T H qdd. The null-space
/// torque is tau0 = H xi with xi the NullSpaceTerm, and N^T keeps it out of the task: J qdd = a exactly.
template <typename Scalar, int N = Eigen::Dynamic>
class OperationalSpaceControl {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  using MatrixN2 = Eigen::Matrix<Scalar, N, 2>;

  OperationalSpaceControl(const Model<Scalar, N>& model, const TaskGains<Scalar>& gains = {},
                          const NullSpaceTerm<Scalar, N>& null_space = {}, double singular_tolerance = 1e-6)
      : model_(model), data_(model_), gains_(gains), null_(null_space), tol_(singular_tolerance),
        llt_(Matrix::Identity(model.n(), model.n())),
        HinvJt_(MatrixN2::Zero(model.n(), 2)), xi_(Vector::Zero(model.n())), grad_(Vector::Zero(model.n())),
        tau0_(Vector::Zero(model.n())) {}

  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    detail::controller_terms(model_, data_, q, qd);
    llt_.compute(data_.H);
    HinvJt_ = data_.J.transpose();
    llt_.solveInPlace(HinvJt_);
    const detail::Matrix2<Scalar> A = data_.J * HinvJt_;  // Lambda^{-1}; its rank is that of J
    Lambda_ = detail::checked_inverse2(A, tol_, "operational-space control");
    const Eigen::Matrix<Scalar, 2, 1> F = Lambda_ * detail::task_acceleration(data_, qd, ref, gains_);
    tau.noalias() = data_.J.transpose() * F;
    tau += data_.nle;
    if (null_.active()) {
      null_.evaluate(q, qd, xi_, grad_);
      tau0_.noalias() = data_.H * xi_;
      // N^T tau0 = tau0 - J^T Lambda J H^{-1} tau0, and J H^{-1} tau0 = (H^{-1} J^T)^T tau0.
      const Eigen::Matrix<Scalar, 2, 1> f0 = Lambda_ * (HinvJt_.transpose() * tau0_);
      tau += tau0_;
      tau.noalias() -= data_.J.transpose() * f0;
    }
  }

  const detail::Matrix2<Scalar>& Lambda() const { return Lambda_; }  ///< task-space inertia of the last call
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  TaskGains<Scalar> gains_;
  NullSpaceTerm<Scalar, N> null_;
  double tol_;
  Eigen::LLT<Matrix> llt_;  // factorised from I at construction: one sized only has no valid info() to copy
  MatrixN2 HinvJt_;
  detail::Matrix2<Scalar> Lambda_ = detail::Matrix2<Scalar>::Zero();
  Vector xi_, grad_, tau0_;
};

}  // namespace nrplanar
