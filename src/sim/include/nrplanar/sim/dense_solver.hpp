/// @file sim/dense_solver.hpp
/// CVODES's dense direct linear solver (Newton's systems (I - gamma J) x = b of BDF steps, forward and backward) on
/// Eigen's LU with partial pivoting: the same factorisation as SUNDIALS's SUNLinSol_Dense, whose column loops and
/// divisions do not vectorise. On an arm's 10-number state Eigen factors in a third and solves in half the time;
/// a run with forward sensitivities solves once per sensitivity and Newton iteration.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {
namespace detail {

/// The solver's content: the LU factors of the last setup and SUNDIALS's last flag (the zero pivot's column + 1).
struct DenseLU {
  explicit DenseLU(sunindextype n) : lu(n) {}
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  sunindextype last_flag = 0;
};

inline DenseLU& dense_lu(SUNLinearSolver S) { return *static_cast<DenseLU*>(S->content); }

/// Factors A (column-major, as SUNDenseMatrix stores it). A zero or non-finite pivot is SUNDIALS's recoverable
/// SUNLS_LUFACT_FAIL, as from SUNLinSol_Dense: CVODE then retries the step with a smaller one.
inline int dense_lu_setup(SUNLinearSolver S, SUNMatrix A) {
  DenseLU& c = dense_lu(S);
  const sunindextype n = SUNDenseMatrix_Rows(A);
  c.lu.compute(Eigen::Map<const Eigen::MatrixXd>(SUNDenseMatrix_Data(A), n, n));
  c.last_flag = 0;
  for (sunindextype i = 0; i < n; ++i)
    if (!(std::abs(c.lu.matrixLU()(i, i)) > 0) || !std::isfinite(c.lu.matrixLU()(i, i))) {
      c.last_flag = i + 1;
      return SUNLS_LUFACT_FAIL;
    }
  return SUNLS_SUCCESS;
}

/// x = A^-1 b with the factors of the last setup (x and b distinct, as CVODES passes them), block by block where
/// b is a whole number of times A's rows long (an augmented state's Newton system, block-diagonal in A).
inline int dense_lu_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype /*tol*/) {
  const sunindextype n = SUNDenseMatrix_Rows(A), length = NV_LENGTH_S(b);
  if (length % n != 0 || NV_LENGTH_S(x) != length) return SUNLS_ILL_INPUT;
  for (sunindextype k = 0; k < length; k += n)  // vector solves: Eigen's blocked matrix solve costs more here
    Eigen::Map<Eigen::VectorXd>(NV_DATA_S(x) + k, n).noalias() =
        dense_lu(S).lu.solve(Eigen::Map<const Eigen::VectorXd>(NV_DATA_S(b) + k, n));
  return SUNLS_SUCCESS;
}

inline int dense_lu_free(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete static_cast<DenseLU*>(S->content);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

/// A dense direct SUNLinearSolver for n x n systems (free it with SUNLinSolFree); null when out of memory. A
/// right-hand side k n long is k blocks, each solved with the one factorisation of the n x n matrix CVODE sets up
/// (the Newton matrix of an augmented state [y, s_1 .. s_p] is block-diagonal in it, sim/integrator.hpp).
inline SUNLinearSolver make_dense_solver(sunindextype n, SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  try {
    S->content = new DenseLU(n);
  } catch (const std::bad_alloc&) {
    SUNLinSolFreeEmpty(S);
    return nullptr;
  }
  S->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  S->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  S->ops->setup = dense_lu_setup;
  S->ops->solve = dense_lu_solve;
  S->ops->lastflag = [](SUNLinearSolver s) { return dense_lu(s).last_flag; };
  S->ops->free = dense_lu_free;
  return S;
}

}  // namespace detail
}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
