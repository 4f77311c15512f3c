/// @file sim/integrator.hpp
/// CVODES behind RAII: one integrator over a state buffer it does not own, every SUNDIALS call checked, and C
/// callbacks that let no exception out (they store it and return CVODE's failure code; the driver rethrows), but
/// the forced unwinding of a thread being ended.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#if defined(__GLIBCXX__)
#include <cxxabi.h>
#endif
#include <cstdlib>
#include <limits>
#include <exception>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Dense>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "options.hpp"  // before the headers that open sim::detail: it names nrplanar::detail as detail
#include "dense_solver.hpp"
#include "vector_ops.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

/// What an integrator integrates: the right-hand side, the event (root) functions.
class Integrable {
 public:
  virtual ~Integrable() = default;
  virtual long dim() const = 0;  ///< the dimension of the state y
  /// ydot = f(t, y); throws whatever the controller or task throws.
  virtual void rhs(double t, const double* y, double* ydot) = 0;
  /// The number of event functions and, for each, the direction that counts (-1 falling, +1 rising, 0 both).
  virtual int root_count() const { return 0; }
  virtual void root_directions(int* /*dir*/) const {}  ///< writes root_count() directions into dir
  /// g_i(t, y) for the events; their zeros are the event times.
  virtual void roots(double /*t*/, const double* /*y*/, double* /*g*/) {}

  /// Forward sensitivities s_j = dy/dp_j (sim/sensitivity.hpp), integrated with y as one state [y, s_1 .. s_p]
  /// in CVODE's error test: their number (0: none), typical magnitudes |p_j| of the parameters (the absolute
  /// tolerance of s_j is that of y over |p_j|), the initial values s_j(t0) and the right-hand side
  /// sdot_j = f_y s_j + df/dp_j. The s_j are the columns of a dim() x sensitivity_count() column-major array.
  virtual int sensitivity_count() const { return 0; }
  /// Writes the sensitivity_count() typical magnitudes |p_j| into pbar.
  virtual void sensitivity_scales(double* /*pbar*/) const {}
  /// Writes s(t0) into s0 (dim() x sensitivity_count(), column-major).
  virtual void sensitivity_initial(double* /*s0*/) const {}
  /// Writes sdot = f_y s + df/dp at (t, y, s) into sdot (both dim() x sensitivity_count(), column-major).
  virtual void sensitivity_rhs(double /*t*/, const double* /*y*/, const double* /*s*/, double* /*sdot*/) {}
  /// [ydot, sdot] at the augmented state Y = [y, s] (Ydot likewise): rhs and sensitivity_rhs, or both from one
  /// evaluation where the system can.
  virtual void augmented_rhs(double t, const double* Y, double* Ydot) {
    rhs(t, Y, Ydot);
    sensitivity_rhs(t, Y, Y + dim(), Ydot + dim());
  }
  /// The exact Jacobian df/dy for Newton's method, column-major (dim x dim); false: CVODE differences f. Runs
  /// with sensitivities and Newton's method must have it: CVODE's difference quotients would write columns of the
  /// augmented state's length into the dim x dim matrix (the Integrator refuses such a run).
  virtual bool has_jacobian() const { return false; }
  /// Writes df/dy at (t, y) into J, column-major (dim() x dim()); called only when has_jacobian().
  virtual void jacobian(double /*t*/, const double* /*y*/, double* /*J*/) {}

  /// Adjoint runs (sim/adjoint.hpp): the forward run keeps CVODES's checkpoints, every this many steps, for a
  /// backward integration of the adjoint system afterwards (0: a plain forward run).
  virtual int adjoint_steps() const { return 0; }
  /// The adjoint system's right-hand side lambda_dot = fB(t, y, lambda), y the forward state interpolated at t.
  virtual void adjoint_rhs(double /*t*/, const double* /*y*/, const double* /*lambda*/, double* /*lambda_dot*/) {}
  /// The rates of the backward quadratures at (t, y, lambda) (adjoint_quadratures() entries).
  virtual void adjoint_quadrature(double /*t*/, const double* /*y*/, const double* /*lambda*/, double* /*rate*/) {}
  /// The number of backward quadratures.
  virtual long adjoint_quadratures() const { return 0; }
  /// d fB / d lambda at (t, y), column-major (dim x dim): Newton's Jacobian of BDF's backward steps.
  virtual void adjoint_jacobian(double /*t*/, const double* /*y*/, double* /*JB*/) {}

  static constexpr int kMaxNonfinite = 100;  ///< non-finite right-hand sides tolerated before the run fails
  int nonfinite_count = 0;   ///< recoverable failures so far
  std::exception_ptr error;  ///< what a callback caught
  std::string error_what;    ///< why it failed
  bool dead = false;         ///< an unrecoverable failure happened: the run cannot go on
};

/// Thrown by a right-hand side whose inputs are not finite: CVODE may retry with a smaller step, which pins down
/// the time where they stop being finite.
class Nonfinite : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline std::string str17(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// The callbacks catch every exception but one: the forced unwinding of a thread that its runtime ends (a daemon
// thread of an interpreter shutting down), which must pass on up the thread's stack.
#if defined(__GLIBCXX__)
#define NRPLANAR_PASS_FORCED_UNWIND \
  catch (abi::__forced_unwind&) {   \
    throw;                          \
  }
#else
#define NRPLANAR_PASS_FORCED_UNWIND
#endif

inline int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* sys = static_cast<Integrable*>(user_data);
  // After an unrecoverable failure CVODES's fixed-point iteration (6.4) keeps trying until max_steps instead of
  // returning CV_RHSFUNC_FAIL: answer those tries at once, and let the driver report the failure.
  if (sys->dead) return -1;
  const sunindextype d = sys->dim();
  try {
    if (NV_LENGTH_S(y) > d)  // the augmented state [y, s_1 .. s_p] of a run with sensitivities
      sys->augmented_rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    else
      sys->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }
  NRPLANAR_PASS_FORCED_UNWIND
  catch (const Nonfinite& e) {
    sys->error = std::current_exception();
    sys->error_what = e.what();
    return ++sys->nonfinite_count < Integrable::kMaxNonfinite ? 1 : -1;
  } catch (const std::exception& e) {
    sys->error = std::current_exception();
    sys->error_what = e.what();
    sys->dead = true;
    return -1;
  } catch (...) {
    sys->error = std::current_exception();
    sys->error_what = "unknown exception";
    sys->dead = true;
    return -1;
  }
  const sunrealtype* f = N_VGetArrayPointer(ydot);
  for (sunindextype i = 0; i < NV_LENGTH_S(ydot); ++i)  // the serial length, inline
    if (!std::isfinite(f[i])) {
      sys->error = nullptr;
      sys->error_what = i < d ? "the state derivative is not finite (component " + std::to_string(i) + ") at t = " +
                                    str17(t)
                              : "the sensitivity derivative is not finite (parameter " + std::to_string(i / d - 1) +
                                    ", component " + std::to_string(i % d) + ") at t = " + str17(t);
      return ++sys->nonfinite_count < Integrable::kMaxNonfinite ? 1 : -1;
    }
  return 0;
}

inline int root_callback(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data) {
  auto* sys = static_cast<Integrable*>(user_data);
  try {
    sys->roots(t, N_VGetArrayPointer(y), g);
    return 0;
  }
  NRPLANAR_PASS_FORCED_UNWIND
  catch (const std::exception& e) {
    sys->error = std::current_exception();
    sys->error_what = e.what();
  } catch (...) {
    sys->error = std::current_exception();
    sys->error_what = "unknown exception";
  }
  return -1;
}

/// The exception being handled into the Integrable's error fields; CVODE's failure code (-1, unrecoverable).
inline int caught(Integrable* sys) {
  sys->error = std::current_exception();
  try {
    throw;
  } catch (const std::exception& e) {
    sys->error_what = e.what();
  } catch (...) {
    sys->error_what = "unknown exception";
  }
  sys->dead = true;
  return -1;
}

inline int jac_callback(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* user_data, N_Vector,
                        N_Vector, N_Vector) {
  auto* sys = static_cast<Integrable*>(user_data);
  if (sys->dead) return -1;
  try {
    sys->jacobian(t, N_VGetArrayPointer(y), SM_DATA_D(J));  // dense: column-major, leading dimension = rows
  }
  NRPLANAR_PASS_FORCED_UNWIND
  catch (...) {
    return caught(sys);
  }
  return 0;
}

inline int adjoint_rhs_callback(sunrealtype t, N_Vector y, N_Vector yB, N_Vector yBdot, void* user_data) {
  auto* sys = static_cast<Integrable*>(user_data);
  if (sys->dead) return -1;
  try {
    sys->adjoint_rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yB), N_VGetArrayPointer(yBdot));
  }
  NRPLANAR_PASS_FORCED_UNWIND
  catch (...) {
    return caught(sys);
  }
  const sunrealtype* d = N_VGetArrayPointer(yBdot);
  for (sunindextype i = 0; i < NV_LENGTH_S(yBdot); ++i)  // the serial length, inline
    if (!std::isfinite(d[i])) {
      sys->error = nullptr;
      sys->error_what = "the adjoint's derivative is not finite (component " + std::to_string(i) + ") at t = " +
                        str17(t) + ": the cost or the closed loop is not finite there";
      sys->dead = true;
      return -1;
    }
  return 0;
}

inline int adjoint_quadrature_callback(sunrealtype t, N_Vector y, N_Vector yB, N_Vector qBdot, void* user_data) {
  auto* sys = static_cast<Integrable*>(user_data);
  if (sys->dead) return -1;
  try {
    sys->adjoint_quadrature(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yB), N_VGetArrayPointer(qBdot));
  }
  NRPLANAR_PASS_FORCED_UNWIND
  catch (...) {
    return caught(sys);
  }
  const sunrealtype* d = N_VGetArrayPointer(qBdot);
  for (sunindextype i = 0; i < NV_LENGTH_S(qBdot); ++i)  // the serial length, inline
    if (!std::isfinite(d[i])) {
      sys->error = nullptr;
      sys->error_what = "the cost's integrand or its gradient is not finite (quadrature " + std::to_string(i) +
                        ") at t = " + str17(t);
      sys->dead = true;
      return -1;
    }
  return 0;
}

inline int adjoint_jac_callback(sunrealtype t, N_Vector y, N_Vector /*yB*/, N_Vector /*fyB*/, SUNMatrix JB,
                                void* user_data, N_Vector, N_Vector, N_Vector) {
  auto* sys = static_cast<Integrable*>(user_data);
  if (sys->dead) return -1;
  try {
    sys->adjoint_jacobian(t, N_VGetArrayPointer(y), SM_DATA_D(JB));
  }
  NRPLANAR_PASS_FORCED_UNWIND
  catch (...) {
    return caught(sys);
  }
  return 0;
}

#if SUNDIALS_VERSION_MAJOR < 7
inline void error_callback(int error_code, const char* module, const char* function, char* msg,
                           void* user_data) noexcept {
  if (error_code >= 0) return;  // warnings: the flags and counters report what matters
  try {
    *static_cast<std::string*>(user_data) = std::string(module) + "." + function + ": " + msg;
  } catch (...) {
  }
}
#endif

struct ContextDeleter {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

}  // namespace detail

/// One CVODES integrator over the state buffer `y` (not owned); members are destroyed in reverse order, so the
/// integrator goes before the solvers, matrix, vector and context it uses.
///
/// A run with forward sensitivities integrates the augmented state Y = [y, s_1 .. s_p] (owned, y copied back after
/// every step) as one CVODE state, which is CVODES's simultaneous corrector without its per-sensitivity vector
/// operations: the error test and the corrector's convergence test take the largest of the blocks' weighted norms
/// (detail::block_wrms_norm, as CVODES's cvSensNorm), s_j's absolute tolerance is atol / |p_j| (as
/// CVodeSensEEtolerances), and Newton's matrix is I - gamma diag(J, .., J), one n x n factorisation for all blocks
/// (it leaves out the blocks' coupling through J's dependence on y, as CVODES's simultaneous corrector does).
class Integrator {
 public:
  /// CVODES set up for `sys` from (t0, y) with the method, tolerances and limits of `o`; y is integrated in place
  /// (with sensitivities: copied back from the augmented state after every step).
  Integrator(Integrable& sys, Eigen::VectorXd& y, const Options& o, double t0)
      : sys_(sys), y_state_(y), ns_(sys.sensitivity_count()) {
    SUNContext ctx = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
    check(SUNContext_Create(SUN_COMM_NULL, &ctx), "SUNContext_Create");
#else
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
#endif
    ctx_.reset(ctx);
    const sunindextype n = y.size();
    if (ns_ > 0) {
      Y_.resize(n * (1 + ns_));
      Y_.head(n) = y;
      sys.sensitivity_initial(Y_.data() + n);
      Yout_.resize(Y_.size());
    }
    double* state = ns_ > 0 ? Y_.data() : y.data();
    y_.reset(N_VMake_Serial(ns_ > 0 ? Y_.size() : n, state, ctx));
    if (!y_) fail_alloc("N_VMake_Serial");
    detail::use_inline_ops(y_.get(), ns_ > 0);  // before CVodeInit: its history and work vectors are clones of y
    // re-pointed at the caller's buffer by interpolate(); the augmented state's interpolations go to Yout_
    out_.reset(N_VMake_Serial(ns_ > 0 ? Y_.size() : n, ns_ > 0 ? Yout_.data() : y.data(), ctx));
    if (!out_) fail_alloc("N_VMake_Serial");
    detail::use_inline_ops(out_.get());  // the interpolation's linear combination runs on its target's table
    mem_.reset(CVodeCreate(o.method == Method::bdf ? CV_BDF : CV_ADAMS, ctx));
    if (!mem_) fail_alloc("CVodeCreate");
#if SUNDIALS_VERSION_MAJOR < 7
    check(CVodeSetErrHandlerFn(mem_.get(), detail::error_callback, &message_), "CVodeSetErrHandlerFn");
#endif
    check(CVodeInit(mem_.get(), detail::rhs_callback, t0, y_.get()), "CVodeInit");
    check(CVodeSetUserData(mem_.get(), &sys_), "CVodeSetUserData");
    if (ns_ > 0) {
      std::vector<double> pbar(ns_, 1.0);
      sys.sensitivity_scales(pbar.data());
      atol_.resize(Y_.size());
      atol_.head(n).setConstant(o.atol);
      for (int j = 0; j < ns_; ++j) atol_.segment(n * (1 + j), n).setConstant(o.atol / std::abs(pbar[j]));
      atolv_.reset(N_VMake_Serial(atol_.size(), atol_.data(), ctx));
      if (!atolv_) fail_alloc("N_VMake_Serial");
      check(CVodeSVtolerances(mem_.get(), o.rtol, atolv_.get()), "CVodeSVtolerances");
    } else {
      check(CVodeSStolerances(mem_.get(), o.rtol, o.atol), "CVodeSStolerances");
    }
    const bool newton = o.newton();
    if (newton) {
      A_.reset(SUNDenseMatrix(n, n, ctx));
      if (!A_) fail_alloc("SUNDenseMatrix");
      LS_.reset(detail::make_dense_solver(n, ctx));
      if (!LS_) fail_alloc("make_dense_solver");
      check(CVodeSetLinearSolver(mem_.get(), LS_.get(), A_.get()), "CVodeSetLinearSolver");
      if (ns_ > 0 && !sys.has_jacobian())
        throw std::logic_error("a run with sensitivities and Newton's method needs the exact Jacobian");
      if (sys.has_jacobian()) check(CVodeSetJacFn(mem_.get(), detail::jac_callback), "CVodeSetJacFn");
    } else {
      NLS_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx));
      if (!NLS_) fail_alloc("SUNNonlinSol_FixedPoint");
      check(CVodeSetNonlinearSolver(mem_.get(), NLS_.get()), "CVodeSetNonlinearSolver");
      check(CVodeSetMaxNonlinIters(mem_.get(), static_cast<int>(o.fixed_point_iterations)), "CVodeSetMaxNonlinIters");
    }
    check(CVodeSetMaxNumSteps(mem_.get(), o.max_steps), "CVodeSetMaxNumSteps");
    if (o.max_step > 0) check(CVodeSetMaxStep(mem_.get(), o.max_step), "CVodeSetMaxStep");
    if (const int nr = sys.root_count(); nr > 0) {
      check(CVodeRootInit(mem_.get(), nr, detail::root_callback), "CVodeRootInit");
      std::vector<int> dir(nr, 0);
      sys.root_directions(dir.data());
      check(CVodeSetRootDirection(mem_.get(), dir.data()), "CVodeSetRootDirection");
      check(CVodeSetNoInactiveRootWarn(mem_.get()), "CVodeSetNoInactiveRootWarn");
      found_.assign(nr, 0);
    }
    if (const int nd = sys.adjoint_steps(); nd > 0) {
      // The forward steps' own polynomials: cubic Hermite pieces (C1 only) cost the backward run 25 % (BDF) to
      // 100 % (Adams) more steps on example 1.
      check(CVodeAdjInit(mem_.get(), nd, CV_POLYNOMIAL), "CVodeAdjInit");
      adjoint_ = true;
    }
  }

  /// One internal step towards tstop (never past it); returns CVODE's flag (negative: failure; CV_ROOT_RETURN: an
  /// event, at the time it happened, see roots_found(); CV_TSTOP_RETURN: tstop reached) and the time reached.
  /// Stepping alone, and interpolating the outputs afterwards (interpolate()), keeps the steps independent of the
  /// output times: a run with other output times follows the same trajectory.
  int step(double tstop, double& t) {
    if (tstop != tstop_) check(CVodeSetStopTime(mem_.get(), tstop), "CVodeSetStopTime");
    tstop_ = tstop;
    sunrealtype tret = t;
    int checkpoints = 0;
    const detail::NormBlocks blocks(ns_ > 0 ? y_state_.size() : 0);
    Yout_t_ = std::numeric_limits<double>::quiet_NaN();  // a new step: the last interpolation is of the old one
    const int flag = adjoint_ ? CVodeF(mem_.get(), tstop, y_.get(), &tret, CV_ONE_STEP, &checkpoints)
                             : CVode(mem_.get(), tstop, y_.get(), &tret, CV_ONE_STEP);
    if (ns_ > 0) y_state_ = Y_.head(y_state_.size());
    t = tret;
    started_ = true;
    if (flag == CV_ROOT_RETURN) check(CVodeGetRootInfo(mem_.get(), found_.data()), "CVodeGetRootInfo");
    return flag;
  }
  /// The state at t within the last step, from CVODE's interpolating polynomial, into `out` (dim of the state).
  void interpolate(double t, Eigen::VectorXd& out) {
    if (ns_ == 0) N_VSetArrayPointer(out.data(), out_.get());
    check(CVodeGetDky(mem_.get(), t, 0, out_.get()), "CVodeGetDky");
    if (ns_ > 0) {
      out = Yout_.head(out.size());
      Yout_t_ = t;  // interpolate_sensitivities at the same sample reads the same interpolation
    }
  }
  /// The sensitivities at t within the last step into `out` (dim x count, column-major), from CVODES's
  /// interpolating polynomial (exact at the step's end); before the first step after a (re)start, their values
  /// there (CVODES has no step to interpolate in: its step size is still 0).
  void interpolate_sensitivities(double t, double* out) {
    const long n = y_state_.size();
    if (started_ && t != Yout_t_) check(CVodeGetDky(mem_.get(), t, 0, out_.get()), "CVodeGetDky");
    const Eigen::VectorXd& from = started_ ? Yout_ : Y_;
    std::copy_n(from.data() + n, n * ns_, out);
  }
  /// True when the run carries forward sensitivities (Integrable::sensitivity_count() > 0).
  bool sensitivities() const { return ns_ > 0; }

  /// After CV_ROOT_RETURN: for each event function, +1 or -1 if it crossed zero (rising, falling), else 0.
  const std::vector<int>& roots_found() const { return found_; }

  /// Restarts at (t, y): after a controller tick or an event the input or the state jumps, so the multistep
  /// history is void.
  void reinit(double t) {
    if (adjoint_)  // CVODES's checkpoints hold one trajectory: a restart would break the backward integration
      throw std::runtime_error("the adjoint gradient needs a run without restarts (events, controller ticks) at t = " +
                               detail::str17(t));
    base_ = stats();
    // the sensitivities go on from their values here, the last step's (the right-hand side is continuous)
    if (ns_ > 0) Y_.head(y_state_.size()) = y_state_;
    check(CVodeReInit(mem_.get(), t, y_.get()), "CVodeReInit");
    started_ = false;
    tstop_ = std::numeric_limits<double>::quiet_NaN();  // set again at the next step
    ++base_.reinits;
  }

  /// The counters so far, summed over re-initialisations (CVodeReInit resets CVODE's own).
  Stats stats() const {
    Stats s = base_;
    long nst = 0, nfe = 0, netf = 0, nni = 0, nncf = 0, nje = 0, nfeLS = 0, nge = 0;
    check(CVodeGetNumSteps(mem_.get(), &nst), "CVodeGetNumSteps");
    check(CVodeGetNumRhsEvals(mem_.get(), &nfe), "CVodeGetNumRhsEvals");
    check(CVodeGetNumErrTestFails(mem_.get(), &netf), "CVodeGetNumErrTestFails");
    check(CVodeGetNumNonlinSolvIters(mem_.get(), &nni), "CVodeGetNumNonlinSolvIters");
    check(CVodeGetNumNonlinSolvConvFails(mem_.get(), &nncf), "CVodeGetNumNonlinSolvConvFails");
    if (LS_) {
      check(CVodeGetNumJacEvals(mem_.get(), &nje), "CVodeGetNumJacEvals");
      check(CVodeGetNumLinRhsEvals(mem_.get(), &nfeLS), "CVodeGetNumLinRhsEvals");
    }
    if (!found_.empty()) check(CVodeGetNumGEvals(mem_.get(), &nge), "CVodeGetNumGEvals");
    if (ns_ > 0) s.sensitivity_rhs_evals += nfe + nfeLS;  // every right-hand side of the augmented state
    s.steps += nst;
    s.rhs_evals += nfe + nfeLS;
    s.error_test_failures += netf;
    s.nonlinear_iterations += nni;
    s.nonlinear_conv_failures += nncf;
    s.jacobian_evals += nje;
    s.root_evals += nge;
    return s;
  }

  const std::string& message() const { return message_; }  ///< CVODE's last error message

  /// CVODE's name of a return flag (CVodeGetReturnFlagName hands over a malloc'ed string).
  static std::string flag_name(int flag) {
    std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
    return name ? std::string(name.get()) : "CVODE flag " + std::to_string(flag);
  }

  /// After a forward run with checkpoints (Integrable::adjoint_steps()): integrates the adjoint system from
  /// (t_end, lambda) back to t0 (tolerances rtol, atol), and the quadratures from `quadrature` (0 at t_end), in the
  /// error test with rtol and quadrature_atol (one per quadrature): their integrands change fast where the
  /// reference does (the line's t0 + T), which a step must not straddle unchecked. At most max_steps steps
  /// between two checkpoints.
  /// Always BDF with Newton's method on the exact Jacobian (Integrable::adjoint_jacobian): the adjoint is driven by
  /// the cost's breakpoints and excites the closed loop's fast modes, which cost Adams three times the steps.
  /// lambda and quadrature are overwritten with their values at t0; returns the backward integration's counters.
  /// Throws on failure (the callback's own exception, if it threw).
  Stats backward(double t_end, double t0, Eigen::VectorXd& lambda, Eigen::VectorXd& quadrature, double rtol,
                 double atol, Eigen::VectorXd& quadrature_atol, long max_steps) {
    SUNContext ctx = ctx_.get();
    const sunindextype n = lambda.size();
    int which = -1;
    check(CVodeCreateB(mem_.get(), CV_BDF, &which), "CVodeCreateB");
    yB_.reset(N_VMake_Serial(n, lambda.data(), ctx));
    qB_.reset(N_VMake_Serial(quadrature.size(), quadrature.data(), ctx));
    if (!yB_ || !qB_) fail_alloc("N_VMake_Serial");
    detail::use_inline_ops(yB_.get());  // before CVodeInitB and CVodeQuadInitB, whose work vectors are clones
    detail::use_inline_ops(qB_.get());
    check(CVodeInitB(mem_.get(), which, detail::adjoint_rhs_callback, t_end, yB_.get()), "CVodeInitB");
    check(CVodeSetUserDataB(mem_.get(), which, &sys_), "CVodeSetUserDataB");
    check(CVodeSStolerancesB(mem_.get(), which, rtol, atol), "CVodeSStolerancesB");
    check(CVodeSetMaxNumStepsB(mem_.get(), which, max_steps), "CVodeSetMaxNumStepsB");
    AB_.reset(SUNDenseMatrix(n, n, ctx));
    if (!AB_) fail_alloc("SUNDenseMatrix");
    LSB_.reset(detail::make_dense_solver(n, ctx));
    if (!LSB_) fail_alloc("make_dense_solver");
    check(CVodeSetLinearSolverB(mem_.get(), which, LSB_.get(), AB_.get()), "CVodeSetLinearSolverB");
    check(CVodeSetJacFnB(mem_.get(), which, detail::adjoint_jac_callback), "CVodeSetJacFnB");
    check(CVodeQuadInitB(mem_.get(), which, detail::adjoint_quadrature_callback, qB_.get()), "CVodeQuadInitB");
    qBtol_.reset(N_VMake_Serial(quadrature_atol.size(), quadrature_atol.data(), ctx));
    if (!qBtol_) fail_alloc("N_VMake_Serial");
    check(CVodeQuadSVtolerancesB(mem_.get(), which, rtol, qBtol_.get()), "CVodeQuadSVtolerancesB");
    check(CVodeSetQuadErrConB(mem_.get(), which, SUNTRUE), "CVodeSetQuadErrConB");
    sys_.error = nullptr;  // the forward run's recovered failures are not the backward run's
    sys_.error_what.clear();
    const detail::NormBlocks blocks(ns_ > 0 ? y_state_.size() : 0);  // CVodeB runs the forward problem again
    if (const int flag = CVodeB(mem_.get(), t0, CV_NORMAL); flag < 0) {
      if (sys_.error) std::rethrow_exception(sys_.error);
      if (!sys_.error_what.empty()) throw std::runtime_error(sys_.error_what);
      check(flag, "CVodeB");
    }
    sunrealtype t = t0;
    check(CVodeGetB(mem_.get(), which, &t, yB_.get()), "CVodeGetB");
    check(CVodeGetQuadB(mem_.get(), which, &t, qB_.get()), "CVodeGetQuadB");
    void* memB = CVodeGetAdjCVodeBmem(mem_.get(), which);
    Stats s;
    check(CVodeGetNumSteps(memB, &s.steps), "CVodeGetNumSteps");
    check(CVodeGetNumRhsEvals(memB, &s.rhs_evals), "CVodeGetNumRhsEvals");
    check(CVodeGetNumErrTestFails(memB, &s.error_test_failures), "CVodeGetNumErrTestFails");
    check(CVodeGetNumNonlinSolvIters(memB, &s.nonlinear_iterations), "CVodeGetNumNonlinSolvIters");
    check(CVodeGetNumNonlinSolvConvFails(memB, &s.nonlinear_conv_failures), "CVodeGetNumNonlinSolvConvFails");
    check(CVodeGetNumJacEvals(memB, &s.jacobian_evals), "CVodeGetNumJacEvals");
    return s;
  }

 private:
  static void fail_alloc(const char* what) { throw std::runtime_error(std::string(what) + " failed (out of memory?)"); }
  void check(int flag, const char* call) const {
    if (flag < 0)
      throw std::runtime_error(std::string(call) + " failed with flag " + std::to_string(flag) +
                               (message_.empty() ? "" : ": " + message_));
  }

  Integrable& sys_;
  Eigen::VectorXd& y_state_;  // the caller's state
  int ns_;                    // the number of sensitivities
  Eigen::VectorXd Y_, Yout_, atol_;  // with sensitivities: the augmented state, its interpolation, its atol
  double Yout_t_ = std::numeric_limits<double>::quiet_NaN();  // the time Yout_ holds within the last step
  std::string message_;
  Stats base_;
  std::vector<int> found_;
  double tstop_ = std::numeric_limits<double>::quiet_NaN();
  std::unique_ptr<std::remove_pointer_t<SUNContext>, detail::ContextDeleter> ctx_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, detail::VectorDeleter> y_, out_, atolv_;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, detail::MatrixDeleter> A_;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, detail::LinearSolverDeleter> LS_;
  std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, detail::NonlinearSolverDeleter> NLS_;
  bool started_ = false;  // a step since the last (re)start
  bool adjoint_ = false;  // a forward run with checkpoints (CVodeF)
  std::unique_ptr<std::remove_pointer_t<N_Vector>, detail::VectorDeleter> yB_, qB_, qBtol_;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, detail::MatrixDeleter> AB_;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, detail::LinearSolverDeleter> LSB_;
  std::unique_ptr<void, detail::CvodeDeleter> mem_;
};

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
