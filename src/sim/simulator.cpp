// The CVODE driver behind nrplanar::sim::simulate and simulate_kinematic.
//
// Every SUNDIALS handle lives in a unique_ptr with its own deleter, every SUNDIALS call is checked, and the C
// callbacks never let an exception out: the right-hand side stores it, returns CVODE's failure code, and the
// driver rethrows it (inside a SimulationError that carries the partial result) once CVode has returned.
#include <nrplanar/sim/simulator.hpp>

#include <nrplanar/aba.hpp>
#include <nrplanar/kinematics.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <sstream>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace nrplanar::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string str(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

void check_vector(const char* name, const VectorXd& v, long n) {
  if (v.size() != n) throw std::invalid_argument(std::string(name) + ": expected size " + std::to_string(n) + ", got " + std::to_string(v.size()));
  for (long i = 0; i < n; ++i)
    if (!std::isfinite(v(i)))
      throw std::invalid_argument(std::string(name) + "[" + std::to_string(i) + "] must be finite, got " + str(v(i)));
}

/// Checks the options (ParameterError naming the field) and returns the output times.
std::vector<double> output_times(const Options& o) {
  catalog::check(o);
  std::vector<double> out;
  if (o.output_times.empty()) {
    const double span = o.t_end - o.t0;
    const long k_end = static_cast<long>(std::ceil(span / o.dt * (1 - 1e-12)));
    out.reserve(k_end + 1);
    for (long k = 0; k < k_end; ++k) out.push_back(o.t0 + k * o.dt);
    out.push_back(o.t_end);
  } else {
    out = o.output_times;
  }
  return out;
}

/// What the driver integrates: the right-hand side, the controller tick (sampled mode) and the output sample.
class System {
 public:
  virtual ~System() = default;
  virtual long dim() const = 0;
  /// ydot = f(t, y); throws whatever the controller or task throws.
  virtual void rhs(double t, const double* y, double* ydot) = 0;
  /// Sampled mode: run the controller once on the state at the tick and hold its output.
  virtual void tick(double t, const double* y) = 0;
  /// Writes output row `row` for (t, y); `tolerant` fills what cannot be evaluated with NaN instead of throwing.
  virtual void record(double t, const double* y, Result& r, long row, bool tolerant) = 0;
  virtual void allocate(Result& r, long rows) const = 0;

  static constexpr int kMaxNonfinite = 100;
  bool sampled = false;
  int nonfinite_count = 0;   ///< recoverable failures so far
  std::exception_ptr error;  ///< what the callback caught
  std::string error_what;    ///< why it failed
};

/// Fills the task columns of row `row` (NaN without a task) and returns the reference for the controller.
void reference_at(const TaskFunction& task, double t, Reference& ref) {
  if (task) {
    task(t, ref);
  } else {
    ref.x.setZero();
    ref.xd.setZero();
    ref.xdd.setZero();
  }
}

void store_task(const TaskFunction& task, const Reference& ref, Result& r, long row) {
  if (task) {
    r.x_ref.row(row) = ref.x.transpose();
    r.xd_ref.row(row) = ref.xd.transpose();
    r.error.row(row) = (ref.x - r.x.row(row).transpose()).transpose();
  } else {
    r.x_ref.row(row).setConstant(kNaN);
    r.xd_ref.row(row).setConstant(kNaN);
    r.error.row(row).setConstant(kNaN);
  }
}

/// Index of the first non-finite entry, or -1.
long first_nonfinite(const VectorXd& v) {
  for (long i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i))) return i;
  return -1;
}

class Nonfinite : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void check_output(const VectorXd& v, const char* what, double t) {
  const long i = first_nonfinite(v);
  if (i >= 0)
    throw Nonfinite(std::string("the controller returned a non-finite ") + what + "[" + std::to_string(i) +
                    "] = " + str(v(i)) + " at t = " + str(t));
}

class DynamicSystem final : public System {
 public:
  DynamicSystem(const Modeld& model, const ControllerFunction& c, const TaskFunction& task)
      : model_(model), kin_(model_), n_(model.n()), controller_(c), task_(task), fd_(model), q_(n_), qd_(n_),
        tau_(VectorXd::Zero(n_)), qdd_(n_) {}

  long dim() const override { return 2 * n_; }

  void rhs(double t, const double* y, double* ydot) override {
    load(y);
    if (!sampled) control(t);
    fd_(q_, qd_, tau_, qdd_);
    Eigen::Map<VectorXd>(ydot, n_) = qd_;
    Eigen::Map<VectorXd>(ydot + n_, n_) = qdd_;
  }

  void tick(double t, const double* y) override {
    load(y);
    control(t);
  }

  void record(double t, const double* y, Result& r, long row, bool tolerant) override {
    load(y);
    r.t(row) = t;
    r.q.row(row) = q_.transpose();
    r.qd.row(row) = qd_.transpose();
    try {
      if (sampled) reference_at(task_, t, ref_);
      else control(t);
      fd_(q_, qd_, tau_, qdd_);
      fast_kinematics(model_, kin_, q_, qd_);
      r.tau.row(row) = tau_.transpose();
      r.qdd.row(row) = qdd_.transpose();
      r.x.row(row) = kin_.x.transpose();
      r.xd.row(row) = (kin_.J * qd_).transpose();
      store_task(task_, ref_, r, row);
    } catch (...) {
      if (!tolerant) throw;
      for (auto* m : {&r.tau, &r.qdd, &r.x, &r.xd, &r.x_ref, &r.xd_ref, &r.error}) m->row(row).setConstant(kNaN);
    }
  }

  void allocate(Result& r, long rows) const override {
    r.t.resize(rows);
    for (auto* m : {&r.q, &r.qd, &r.qdd, &r.tau}) m->resize(rows, n_);
    for (auto* m : {&r.x, &r.xd, &r.x_ref, &r.xd_ref, &r.error}) m->resize(rows, 2);
  }

  long controller_calls = 0;

 private:
  void load(const double* y) {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    qd_ = Eigen::Map<const VectorXd>(y + n_, n_);
  }
  void control(double t) {
    reference_at(task_, t, ref_);
    controller_(t, q_, qd_, ref_, tau_);
    ++controller_calls;
    check_output(tau_, "torque tau", t);
  }

  Modeld model_;
  Data<double> kin_;  // x and J of the output samples
  long n_;
  const ControllerFunction& controller_;
  const TaskFunction& task_;
  ForwardDynamics fd_;
  Reference ref_;
  VectorXd q_, qd_, tau_, qdd_;
};

class KinematicSystem final : public System {
 public:
  KinematicSystem(const Modeld& model, const VelocityFunction& c, const TaskFunction& task)
      : model_(model), data_(model_), n_(model.n()), controller_(c), task_(task), q_(n_), qd_(VectorXd::Zero(n_)) {}

  long dim() const override { return n_; }

  void rhs(double t, const double* y, double* ydot) override {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    if (!sampled) control(t);
    Eigen::Map<VectorXd>(ydot, n_) = qd_;
  }

  void tick(double t, const double* y) override {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    control(t);
  }

  void record(double t, const double* y, Result& r, long row, bool tolerant) override {
    q_ = Eigen::Map<const VectorXd>(y, n_);
    r.t(row) = t;
    r.q.row(row) = q_.transpose();
    try {
      if (sampled) reference_at(task_, t, ref_);
      else control(t);
      fast_kinematics(model_, data_, q_, qd_);
      r.qd.row(row) = qd_.transpose();
      r.x.row(row) = data_.x.transpose();
      r.xd.row(row) = (data_.J * qd_).transpose();
      store_task(task_, ref_, r, row);
    } catch (...) {
      if (!tolerant) throw;
      for (auto* m : {&r.qd, &r.x, &r.xd, &r.x_ref, &r.xd_ref, &r.error}) m->row(row).setConstant(kNaN);
    }
  }

  void allocate(Result& r, long rows) const override {
    r.t.resize(rows);
    r.q.resize(rows, n_);
    r.qd.resize(rows, n_);
    r.qdd.resize(rows, 0);
    r.tau.resize(rows, 0);
    for (auto* m : {&r.x, &r.xd, &r.x_ref, &r.xd_ref, &r.error}) m->resize(rows, 2);
  }

  long controller_calls = 0;

 private:
  void control(double t) {
    reference_at(task_, t, ref_);
    controller_(t, q_, ref_, qd_);
    ++controller_calls;
    check_output(qd_, "joint velocity qd", t);
  }

  Modeld model_;
  Data<double> data_;
  long n_;
  const VelocityFunction& controller_;
  const TaskFunction& task_;
  Reference ref_;
  VectorXd q_, qd_;
};

}  // namespace
}  // namespace nrplanar::sim

// The C callbacks: no exception may leave them.
extern "C" {
static int nrplanar_sim_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) noexcept {
  auto* sys = static_cast<nrplanar::sim::System*>(user_data);
  try {
    sys->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  } catch (const nrplanar::sim::Nonfinite& e) {
    // Recoverable: CVODE retries with smaller steps, which pins down the time where the input stops being finite;
    // after kMaxNonfinite such retries the time is known well enough and the run stops.
    sys->error = std::current_exception();
    sys->error_what = e.what();
    return ++sys->nonfinite_count < nrplanar::sim::System::kMaxNonfinite ? 1 : -1;
  } catch (const std::exception& e) {
    sys->error = std::current_exception();
    sys->error_what = e.what();
    return -1;
  } catch (...) {
    sys->error = std::current_exception();
    sys->error_what = "unknown exception";
    return -1;
  }
  const sunrealtype* d = N_VGetArrayPointer(ydot);
  for (sunindextype i = 0; i < N_VGetLength(ydot); ++i)
    if (!std::isfinite(d[i])) {
      sys->error = nullptr;
        sys->error_what = "the state derivative is not finite (component " + std::to_string(i) + ") at t = " +
                        nrplanar::sim::str(t);
      return ++sys->nonfinite_count < nrplanar::sim::System::kMaxNonfinite ? 1 : -1;
    }
  return 0;
}

#if SUNDIALS_VERSION_MAJOR < 7
static void nrplanar_sim_error(int error_code, const char* module, const char* function, char* msg,
                               void* user_data) noexcept {
  if (error_code >= 0) return;  // warnings: the flags and counters report what matters
  try {
    *static_cast<std::string*>(user_data) = std::string(module) + "." + function + ": " + msg;
  } catch (...) {
  }
}
#endif
}

namespace nrplanar::sim {
namespace {

struct ContextDeleter {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

/// One CVODE integrator over a state buffer it does not own; members are destroyed in reverse order, so the
/// integrator goes before the solver, matrix, vector and context it uses.
class Cvode {
 public:
  Cvode(System& sys, VectorXd& y, const Options& o, double t0) : sys_(sys) {
    SUNContext ctx = nullptr;
#if SUNDIALS_VERSION_MAJOR >= 7
    check(SUNContext_Create(SUN_COMM_NULL, &ctx), "SUNContext_Create");
#else
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
#endif
    ctx_.reset(ctx);
    const sunindextype n = y.size();
    y_.reset(N_VMake_Serial(n, y.data(), ctx));
    if (!y_) fail_alloc("N_VMake_Serial");
    A_.reset(SUNDenseMatrix(n, n, ctx));
    if (!A_) fail_alloc("SUNDenseMatrix");
    LS_.reset(SUNLinSol_Dense(y_.get(), A_.get(), ctx));
    if (!LS_) fail_alloc("SUNLinSol_Dense");
    mem_.reset(CVodeCreate(o.method == Method::bdf ? CV_BDF : CV_ADAMS, ctx));
    if (!mem_) fail_alloc("CVodeCreate");
#if SUNDIALS_VERSION_MAJOR < 7
    check(CVodeSetErrHandlerFn(mem_.get(), nrplanar_sim_error, &message_), "CVodeSetErrHandlerFn");
#endif
    check(CVodeInit(mem_.get(), nrplanar_sim_rhs, t0, y_.get()), "CVodeInit");
    check(CVodeSetUserData(mem_.get(), &sys_), "CVodeSetUserData");
    check(CVodeSStolerances(mem_.get(), o.rtol, o.atol), "CVodeSStolerances");
    check(CVodeSetLinearSolver(mem_.get(), LS_.get(), A_.get()), "CVodeSetLinearSolver");
    check(CVodeSetMaxNumSteps(mem_.get(), o.max_steps), "CVodeSetMaxNumSteps");
    if (o.max_step > 0) check(CVodeSetMaxStep(mem_.get(), o.max_step), "CVodeSetMaxStep");
  }

  /// Advances to tout without passing tstop; returns CVODE's flag (negative: failure) and the time reached.
  int advance(double tout, double tstop, double& t) {
    check(CVodeSetStopTime(mem_.get(), tstop), "CVodeSetStopTime");
    sunrealtype tret = t;
    const int flag = CVode(mem_.get(), tout, y_.get(), &tret, CV_NORMAL);
    t = tret;
    return flag;
  }

  /// Restarts at (t, y) after a controller tick: the input jumps, so the multistep history is void.
  void reinit(double t) {
    collect();
    check(CVodeReInit(mem_.get(), t, y_.get()), "CVodeReInit");
    ++base_.reinits;
  }

  /// The counters so far, summed over re-initialisations (CVodeReInit resets CVODE's own).
  Stats stats() const {
    Stats s = base_;
    long nst = 0, nfe = 0, netf = 0, nni = 0, nncf = 0, nje = 0, nfeLS = 0;
    check(CVodeGetNumSteps(mem_.get(), &nst), "CVodeGetNumSteps");
    check(CVodeGetNumRhsEvals(mem_.get(), &nfe), "CVodeGetNumRhsEvals");
    check(CVodeGetNumErrTestFails(mem_.get(), &netf), "CVodeGetNumErrTestFails");
    check(CVodeGetNumNonlinSolvIters(mem_.get(), &nni), "CVodeGetNumNonlinSolvIters");
    check(CVodeGetNumNonlinSolvConvFails(mem_.get(), &nncf), "CVodeGetNumNonlinSolvConvFails");
    check(CVodeGetNumJacEvals(mem_.get(), &nje), "CVodeGetNumJacEvals");
    check(CVodeGetNumLinRhsEvals(mem_.get(), &nfeLS), "CVodeGetNumLinRhsEvals");
    s.steps += nst;
    s.rhs_evals += nfe + nfeLS;
    s.error_test_failures += netf;
    s.nonlinear_iterations += nni;
    s.nonlinear_conv_failures += nncf;
    s.jacobian_evals += nje;
    return s;
  }

  const std::string& message() const { return message_; }

 private:
  void collect() {
    const Stats s = stats();
    base_ = s;
  }
  static void fail_alloc(const char* what) { throw std::runtime_error(std::string(what) + " failed (out of memory?)"); }
  void check(int flag, const char* call) const {
    if (flag < 0)
      throw std::runtime_error(std::string(call) + " failed with flag " + std::to_string(flag) +
                               (message_.empty() ? "" : ": " + message_));
  }

  System& sys_;
  std::string message_;
  Stats base_;
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> ctx_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y_;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> A_;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter> LS_;
  std::unique_ptr<void, CvodeDeleter> mem_;
};

/// CVODE's name of a return flag (CVodeGetReturnFlagName hands over a malloc'ed string).
std::string flag_name(int flag) {
  std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
  return name ? std::string(name.get()) : "CVODE flag " + std::to_string(flag);
}

void shrink(Result& r, long rows) {
  r.t.conservativeResize(rows);
  for (auto* m : {&r.q, &r.qd, &r.qdd, &r.tau, &r.x, &r.xd, &r.x_ref, &r.xd_ref, &r.error})
    m->conservativeResize(rows, m->cols());
}

/// Integrates `sys` from y over the output times; on failure throws SimulationError with everything recorded
/// so far plus a last row at the time the solver reached.
Result run(System& sys, VectorXd y, const Options& o, long& controller_calls) {
  const std::vector<double> outs = output_times(o);
  const bool sampled = o.control_period > 0;
  sys.sampled = sampled;
  Result r;
  sys.allocate(r, static_cast<long>(outs.size()) + 1);  // + 1: room for the last state of a failed run
  long row = 0;
  double t = o.t0;
  long tick = 0;
  auto next_tick = [&] { return sampled ? o.t0 + static_cast<double>(tick) * o.control_period : o.t_end; };

  std::unique_ptr<Cvode> cv;
  auto fail = [&](const std::string& why, int flag, std::exception_ptr cause) {
    if (row == 0 || r.t(row - 1) < t) sys.record(t, y.data(), r, row++, true);
    shrink(r, row);
    if (cv) r.stats = cv->stats();
    r.stats.controller_calls = controller_calls;
    std::string solver = cv && flag != 0 ? cv->message() : std::string();
    std::ostringstream os;
    os << "simulation failed at t = " << str(t) << ": " << why;
    if (flag != 0) os << " (CVODE flag " << flag << (solver.empty() ? "" : ", " + solver) << ")";
    throw SimulationError(os.str(), t, flag, solver, std::move(r), std::move(cause));
  };
  // Failures of the controller or task outside CVODE (ticks, output samples).
  auto guarded = [&](auto&& f) {
    try {
      f();
    } catch (const std::exception& e) {
      fail(e.what(), 0, std::current_exception());
    }
  };

  if (sampled) {
    guarded([&] { sys.tick(t, y.data()); });
    ++tick;
  }
  cv = std::make_unique<Cvode>(sys, y, o, o.t0);
  // Output times and ticks computed differently (k dt and k period) can differ by an ulp where they should
  // coincide; CVODE cannot integrate over such a gap right after a re-init (CV_TOO_CLOSE), so times this close
  // count as one.
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); };
  for (double tout : outs) {
    for (;;) {
      if (sampled && (t >= next_tick() || same(t, next_tick()))) {
        guarded([&] { sys.tick(t, y.data()); });
        cv->reinit(t);
        ++tick;
        continue;
      }
      if (t >= tout || same(t, tout)) break;
      const double stop = std::min(next_tick(), o.t_end);
      const double target = same(tout, stop) ? stop : std::min(tout, stop);
      sys.error = nullptr;
      sys.error_what.clear();
      const int flag = cv->advance(target, stop, t);
      if (flag < 0) {
        fail(!sys.error_what.empty() ? sys.error_what : flag_name(flag), flag, sys.error);
      }
    }
    guarded([&] { sys.record(tout, y.data(), r, row, false); });
    ++row;
    if (o.observer) {
      r.stats = cv->stats();
      r.stats.controller_calls = controller_calls;
      bool go = true;
      guarded([&] { go = o.observer(r, row); });
      if (!go) fail("stopped by the observer", 0, nullptr);
    }
  }
  shrink(r, row);
  r.stats = cv->stats();
  r.stats.controller_calls = controller_calls;
  return r;
}

}  // namespace

ForwardDynamics::ForwardDynamics(const Modeld& model) : model_(model), data_(model_) {}

void ForwardDynamics::operator()(const VectorXd& q, const VectorXd& qd, const VectorXd& tau, VectorXd& qdd) {
  qdd = aba(model_, data_, q, qd, tau);
}

Result simulate(const Modeld& model, const ControllerFunction& controller, const TaskFunction& task,
                const VectorXd& q0, const VectorXd& qd0, const Options& options) {
  const long n = model.n();
  check_vector("q0", q0, n);
  check_vector("qd0", qd0, n);
  if (!controller) throw std::invalid_argument("controller: is empty");
  DynamicSystem sys(model, controller, task);
  VectorXd y(2 * n);
  y << q0, qd0;
  return run(sys, y, options, sys.controller_calls);
}

Result simulate_kinematic(const Modeld& model, const VelocityFunction& controller, const TaskFunction& task,
                          const VectorXd& q0, const Options& options) {
  check_vector("q0", q0, model.n());
  if (!controller) throw std::invalid_argument("controller: is empty");
  KinematicSystem sys(model, controller, task);
  return run(sys, q0, options, sys.controller_calls);
}

}  // namespace nrplanar::sim
