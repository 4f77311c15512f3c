/// @file sim/blueprint.hpp
/// What a differentiable run needs of its controller and task: the same catalog class built on double (the plain
/// right-hand side) and on Dual (its exact derivatives) from one Params struct, behind type-erased factories, and
/// the names of the parameters it can be differentiated by.
#pragma once

#include <nrplanar/abi.hpp>

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include <nrplanar/task/reference.hpp>

#include "dual.hpp"
#include "simulator.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

/// The task reference on Dual: every quantity of TaskReference with its derivatives by the seeded parameters.
using DualReference = TaskReference<Dual>;
/// tau(t, q, qd, ref) on Dual: the controller of a blueprint, built for one seeded arm and seeding.
using DualController =
    std::function<void(const Dual& t, const DualVector& q, const DualVector& qd, const DualReference& ref, DualVector& tau)>;
/// The task reference at t on Dual.
using DualTask = std::function<void(const Dual& t, DualReference& ref)>;

/// A dynamic controller that can be built on double and on Dual from the same parameters.
struct ControllerBlueprint {
  std::string title;                 ///< the catalog class ("PseudoinverseControl"), for messages
  std::vector<FieldSize> fields;     ///< the parameters it can be differentiated by
  std::function<ControllerFunction()> make;  ///< a fresh double controller
  /// A fresh Dual controller with its own parameters seeded by the Seeding. Its model is its own (the arm it was
  /// built for), never seeded: the arm's parameters a run is differentiated by are the plant's, and a controller
  /// built on a model keeps it when the plant changes (as a controller built on a nominal model does).
  std::function<DualController(const Seeding& seeding)> make_dual;
};

/// A task that can be built on double and on Dual from the same parameters (empty `make`: no task).
struct TaskBlueprint {
  /// The catalog class ("LineTask"), for messages.
  std::string title;
  /// The parameters it can be differentiated by.
  std::vector<FieldSize> fields;
  /// A fresh double task; empty: no task.
  std::function<TaskFunction()> make;
  /// A fresh Dual task with its own parameters seeded by the Seeding.
  std::function<DualTask(const Seeding& seeding)> make_dual;
  /// True without a task (no `make`).
  bool empty() const { return !make; }
};

/// The blueprint of the catalog controller C (C = PseudoinverseControl<double>, ...) with parameters `params`
/// (checked here: ParameterError names the field). Kinematic controllers have no blueprint (no torque to
/// differentiate a dynamic run through), nor have controllers with internal states (ParameterError).
template <typename C>
ControllerBlueprint controller_blueprint(const Modeld& model, const typename C::Params& params) {
  using CD = rebind_t<C, Dual>;
  if constexpr (catalog::has_states<C>::value)
    detail::fail("controller", std::string(C::Params::kind.title) + " has internal states, which sensitivities and "
                               "the exact Jacobian do not differentiate yet");
  ControllerBlueprint b;
  b.title = C::Params::kind.title;
  b.fields = differentiable_fields(params);
  const C prototype(model, params);  // checks the parameters
  b.make = [prototype]() -> ControllerFunction {
    auto c = std::make_shared<C>(prototype);
    return [c](double t, const VectorXd& q, const VectorXd& qd, const Reference& r, VectorXd& tau) {
      c->compute(t, q, qd, r, tau);
    };
  };
  b.make_dual = [model, params](const Seeding& s) -> DualController {
    Seeding unseeded = s;
    unseeded.start.clear();
    auto c = std::make_shared<CD>(lift_model(model, unseeded), lift_params(params, s));
    return [c](const Dual& t, const DualVector& q, const DualVector& qd, const DualReference& r, DualVector& tau) {
      c->compute(t, q, qd, r, tau);
    };
  };
  return b;
}

/// The blueprint of the catalog task T (T = LineTask<double>, ...) with parameters `params` (checked here).
template <typename T>
TaskBlueprint task_blueprint(const typename T::Params& params) {
  using TD = rebind_t<T, Dual>;
  TaskBlueprint b;
  b.title = T::Params::kind.title;
  b.fields = differentiable_fields(params);
  auto task = std::make_shared<const T>(params);  // checks the parameters
  b.make = [task]() -> TaskFunction { return [task](double t, Reference& r) { (*task)(t, r); }; };
  b.make_dual = [params](const Seeding& s) -> DualTask {
    auto task_dual = std::make_shared<const TD>(lift_params(params, s));
    return [task_dual](const Dual& t, DualReference& r) { (*task_dual)(t, r); };
  };
  return b;
}

/// w(q) on Dual: a criterion of a blueprint, built on one seeded arm (its derivatives carry the arm's).
using DualCriterion = std::function<Dual(const DualVector& q)>;

/// A built-in criterion w(q) as a term of a run's cost (sim/cost.hpp), built on double (its value at the samples)
/// and on Dual for a pass's seeded arm (its exact derivatives by q and by the arm's parameters).
struct CriterionBlueprint {
  std::string title;  ///< the catalog class ("Manipulability"), for messages
  std::function<std::function<double(const VectorXd& q)>()> make;  ///< a fresh double criterion's value w(q)
  std::function<DualCriterion(const DualModel& arm)> make_dual;     ///< a fresh Dual criterion on `arm`
  /// True without a criterion (no `make`).
  bool empty() const { return !make; }
};

/// The blueprint of the catalog criterion C (C = Manipulability<double>, ...) built for `model` with parameters
/// `params` (checked here). The Dual criterion takes the parameters as constants: ParameterError for those that do
/// not lift (ObstacleClearance's obstacles).
template <typename C>
CriterionBlueprint criterion_blueprint(const Modeld& model, const typename C::Params& params) {
  using CD = rebind_t<C, Dual>;
  CriterionBlueprint b;
  b.title = C::Params::kind.title;
  static_cast<void>(C(model, params));  // checks the parameters
  b.make = [model, params]() -> std::function<double(const VectorXd&)> {
    auto c = std::make_shared<C>(model, params);
    return [c](const VectorXd& q) { return c->value(q); };
  };
  auto lifted = [&] {
    if constexpr (std::is_same_v<typename CD::Params, typename C::Params>) return params;
    else return lift_params(params, Seeding{});
  }();
  b.make_dual = [lifted](const DualModel& arm) -> DualCriterion {
    auto c = std::make_shared<CD>(arm, lifted);
    return [c](const DualVector& q) { return c->value(q); };
  };
  return b;
}

/// One named parameter of a differentiable run: its group, field, entries and place in the flat list.
struct Parameter {
  /// \var group
  /// The Group the parameter belongs to.

  /// The groups of a run's parameters: the controller's, the task's, the arm's (the plant's model) and the
  /// initial state (q0, qd0).
  enum Group { controller, task, model, initial } group;
  std::string name;  ///< the field's name as given ("Kp", "m", "q0", "points")
  long size;         ///< its entries
  long offset;       ///< index of its first entry in the run's flat parameter list
  double scale;      ///< its typical magnitude (FieldSize::scale)
};

/// The flat parameter list of names: each a differentiable field of the controller, of the task, of the arm
/// (model_fields) or "q0"/"qd0". ParameterError for an unknown, repeated or ambiguous name, listing the allowed
/// ones.
inline std::vector<Parameter> resolve_parameters(const std::vector<std::string>& names, const Modeld& model,
                                                 const ControllerBlueprint& c, const TaskBlueprint& t) {
  const long n = model.n();
  struct Candidate {
    Parameter::Group group;
    FieldSize field;
  };
  std::vector<Candidate> all;
  for (const auto& f : c.fields) all.push_back({Parameter::controller, f});
  for (const auto& f : t.fields) all.push_back({Parameter::task, f});
  for (const auto& f : model_fields(model)) all.push_back({Parameter::model, f});
  all.push_back({Parameter::initial, {"q0", n}});
  all.push_back({Parameter::initial, {"qd0", n}});
  std::vector<Parameter> out;
  long offset = 0;
  for (const auto& name : names) {
    const Candidate* hit = nullptr;
    for (const auto& cand : all)
      if (cand.field.name == name) {
        if (hit)
          throw ParameterError("sensitivities", "sensitivities: '" + name + "' is a parameter of both the " +
                                                    (hit->group == Parameter::controller ? c.title : t.title) +
                                                    " and the " + (cand.group == Parameter::task ? t.title : "arm"));
        hit = &cand;
      }
    if (!hit) {
      std::string allowed;
      for (const auto& cand : all) allowed += (allowed.empty() ? "" : ", ") + cand.field.name;
      throw ParameterError("sensitivities", "sensitivities: unknown parameter '" + name + "'; the parameters of " +
                                                "this run (" + c.title + (t.empty() ? "" : ", " + t.title) +
                                                ", the arm, the initial state): " + allowed);
    }
    for (const auto& p : out)
      if (p.name == name) throw ParameterError("sensitivities", "sensitivities: '" + name + "' is given twice");
    if (hit->field.size == 0)
      throw ParameterError("sensitivities", "sensitivities: '" + name + "' is not set in this run (no entries)");
    out.push_back({hit->group, name, hit->field.size, offset, hit->field.scale});
    offset += hit->field.size;
  }
  return out;
}

/// The total number of entries of a parameter list.
inline long parameter_count(const std::vector<Parameter>& ps) {
  return ps.empty() ? 0 : ps.back().offset + ps.back().size;
}

/// The Seeding of one group for the parameters first .. first + size - 1 of the flat list, at the derivatives
/// direction .. direction + size - 1.
inline Seeding seeding_of(const std::vector<Parameter>& ps, Parameter::Group group, int first, int size,
                          int direction = 0) {
  Seeding s;
  s.first = first;
  s.size = size;
  s.direction = direction;
  for (const auto& p : ps)
    if (p.group == group) s.start[p.name] = static_cast<int>(p.offset);
  return s;
}

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
