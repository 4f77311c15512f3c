// Blueprints of the built-in controllers and tasks: found by the kind's name in the catalog's tuples, their
// parameters converted back from the canonical dict (the one conversion every built object went through); and the
// differentiated run and the adjoint gradient, so that every Dual instantiation of the module is in this file.
#include "blueprints.hpp"

#include <algorithm>
#include <tuple>

#include <nrplanar/control.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/task.hpp>

#include "bindings.hpp"
#include "kinds.hpp"

namespace nrplanar::python {

namespace {

template <typename T, typename = void>
struct is_kinematic : std::false_type {};
template <typename T>
struct is_kinematic<T, std::void_t<decltype(T::kinematic)>> : std::bool_constant<T::kinematic> {};

template <typename C>
bool try_controller(const PyController& c, sim::ControllerBlueprint& out) {
  using P = typename C::Params;
  if constexpr (is_kinematic<C>::value) {
    return false;
  } else {
    if (c.name != P::kind.name) return false;
    const Context ctx{c.model, c.n};
    py::dict specs;
    const P params = params_from<P>(c.params, ctx, specs);
    try {
      out = sim::controller_blueprint<C>(c.model.cast<const PyModel&>().model, params);
    } catch (const ParameterError& e) {
      raise_parameter_error(P::kind.title, e);
    }
    return true;
  }
}

template <typename... C>
bool find_controller(const PyController& c, sim::ControllerBlueprint& out, std::tuple<C...>*) {
  return (try_controller<C>(c, out) || ...);
}

template <typename T>
bool try_task(const PyTask& t, sim::TaskBlueprint& out) {
  using P = typename T::Params;
  if (t.name != P::kind.name) return false;
  if constexpr (needs_model<T>::value) {  // its parameters do not lift: the reference is a solution built from them
    throw py::type_error("sensitivities: " + t.description + " cannot be differentiated: its reference is the "
                         "time-optimal solution built from the arm, not a function of its parameters on dual numbers");
  } else {
    py::dict specs;
    const P params = params_from<P>(t.params, Context{}, specs);
    try {
      out = sim::task_blueprint<T>(params);
    } catch (const ParameterError& e) {
      raise_parameter_error(P::kind.title, e);
    }
    return true;
  }
}

template <typename... T>
bool find_task(const PyTask& t, sim::TaskBlueprint& out, std::tuple<T...>*) {
  return (try_task<T>(t, out) || ...);
}

template <typename C>
bool try_criterion(const std::string& kind, const py::dict& kw, const Context& ctx, sim::CriterionBlueprint& out) {
  using P = typename C::Params;
  if (kind != P::kind.name) return false;
  py::dict specs;
  const P params = params_from<P>(kw, ctx, specs);
  try {
    out = sim::criterion_blueprint<C>(ctx.model.cast<const PyModel&>().model, params);
  } catch (const ParameterError& e) {
    raise_parameter_error(P::kind.title, e);
  }
  return true;
}

template <typename... C>
bool find_criterion(const std::string& kind, const py::dict& kw, const Context& ctx, sim::CriterionBlueprint& out,
                    std::tuple<C...>*) {
  return (try_criterion<C>(kind, kw, ctx, out) || ...);
}

}  // namespace

sim::CriterionBlueprint criterion_blueprint_of(const py::object& criterion, const py::object& model) {
  sim::CriterionBlueprint out;
  const Context ctx{model, model.cast<const PyModel&>().model.n()};
  const py::object spec = criterion_value(criterion, ctx, "criterion").spec;  // checked, canonical, for this arm
  if (spec.is_none()) return out;
  py::dict kw;
  std::string kind;
  for (auto item : spec.cast<py::dict>()) {
    if (std::string(py::str(item.first)) == "kind") kind = py::str(item.second);
    else kw[item.first] = item.second;
  }
  find_criterion(kind, kw, ctx, out, static_cast<Criteria<double>*>(nullptr));
  return out;
}

py::tuple criterion_derivatives(const py::object& criterion, const py::object& model, const Eigen::MatrixXd& q,
                                const std::vector<std::string>& wrt) {
  const Modeld& arm = model.cast<const PyModel&>().model;
  const long n = arm.n(), T = q.rows();
  if (q.cols() != n || !q.allFinite())
    throw py::value_error("q: expected a finite array of shape (samples, " + std::to_string(n) + "), got (" +
                          std::to_string(T) + ", " + std::to_string(q.cols()) + ")" +
                          (q.allFinite() ? "" : " with NaN or inf"));
  const sim::CriterionBlueprint b = criterion_blueprint_of(criterion, model);
  if (b.empty()) throw py::value_error("criterion: None has no derivatives; give a criterion");
  // The directions: q's n entries, then the entries of the arm's parameters among wrt, in model_fields' order.
  sim::Seeding seeding;
  std::vector<sim::FieldSize> fields;
  long total = n;
  for (const auto& f : sim::model_fields(arm))
    if (std::find(wrt.begin(), wrt.end(), f.name) != wrt.end()) {
      fields.push_back(f);
      seeding.start[f.name] = static_cast<int>(total);
      total += f.size;
    }
  Eigen::VectorXd w(T);
  Eigen::MatrixXd D(T, total);
  for (long first = 0; first < total; first += sim::kMaxDirections) {
    seeding.first = static_cast<int>(first);
    seeding.size = static_cast<int>(std::min<long>(sim::kMaxDirections, total - first));
    try {
      const sim::DualCriterion wd = b.make_dual(sim::lift_model(arm, seeding));
      sim::DualVector qs(n);
      for (long t = 0; t < T; ++t) {
        for (long i = 0; i < n; ++i) {
          qs(i) = sim::Dual(q(t, i), sim::Derivatives::Zero());
          if (i >= first && i < first + seeding.size) qs(i).derivatives()(i - first) = 1.0;
        }
        const sim::Dual v = wd(qs);
        w(t) = v.value();
        for (int k = 0; k < seeding.size; ++k) D(t, first + k) = v.derivatives()(k);
      }
    } catch (const ParameterError& e) {
      raise_parameter_error(b.title, e);
    }
  }
  py::dict by_arm;
  long offset = n;
  for (const auto& f : fields) {
    by_arm[f.name.c_str()] = Eigen::MatrixXd(D.middleCols(offset, f.size));
    offset += f.size;
  }
  return py::make_tuple(w, Eigen::MatrixXd(D.leftCols(n)), by_arm);
}

sim::ControllerBlueprint controller_blueprint_of(const py::object& controller) {
  if (!py::isinstance<PyController>(controller))
    throw py::type_error("sensitivities: need a built-in controller (derivatives go through its C++ code), got " +
                         describe(controller));
  const auto& c = controller.cast<const PyController&>();
  sim::ControllerBlueprint out;
  if (c.kinematic || !find_controller(c, out, static_cast<Controllers<double>*>(nullptr)))
    throw py::type_error("sensitivities: " + c.description + " is not a dynamic built-in controller");
  return out;
}

sim::TaskBlueprint task_blueprint_of(const py::object& task) {
  sim::TaskBlueprint out;
  if (task.is_none()) return out;
  if (!py::isinstance<PyTask>(task))
    throw py::type_error("sensitivities: need None or a built-in task (derivatives go through its C++ code), got " +
                         describe(task));
  if (!find_task(task.cast<const PyTask&>(), out, static_cast<Tasks<double>*>(nullptr)))
    throw py::type_error("sensitivities: no blueprint for the task " + task.cast<const PyTask&>().description);
  return out;
}

sim::Result run_differentiated(const Modeld& model, const sim::ControllerBlueprint& controller,
                               const sim::TaskBlueprint& task, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
                               const sim::Differentiation& d, const sim::Options& options, const sim::Plant& plant) {
  return sim::simulate_differentiated(model, controller, task, q0, qd0, d, options, plant);
}

sim::AdjointGradient run_adjoint(const Modeld& model, const sim::ControllerBlueprint& controller,
                                 const sim::TaskBlueprint& task, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
                                 const std::vector<std::string>& wrt, const sim::Cost& cost,
                                 const sim::Options& options, const sim::Plant& plant) {
  return sim::adjoint_gradient(model, controller, task, q0, qd0, wrt, cost, options, plant);
}

}  // namespace nrplanar::python
