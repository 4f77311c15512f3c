// The catalog in Python: every kind's field table turned into keyword arguments, checks, defaults and docs, by one
// template, so that a kind declared in C++ (include/nrplanar/catalog.hpp) needs no binding code of its own.
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nrplanar/catalog.hpp>
#include <nrplanar/task/parameter.hpp>
#include <nrplanar/world/obstacles.hpp>

#include "convert.hpp"

namespace nrplanar::python {

/// What a conversion knows about the call: the arm (an nrplanar.Model, for joint vectors and for criteria built
/// from a name), or only its number of joints when a run file is checked without building anything.
struct Context {
  py::object model = py::none();
  long n = -1;
};

/// One kind as the Python side sees it: its table as plain data, a builder of the native object and a checker
/// that returns the canonical parameters (defaults filled in) without building anything.
struct Entry {
  std::string group;  ///< "controller", "task", "criterion", "solver", "arm", "obstacle", ...
  std::string name, title, summary;
  bool follows_task = false, kinematic = false;  ///< catalog::KindFlags
  py::list fields;  ///< dicts: name, type, unit, doc, range, choices, flags, required, default
  py::list signals;  ///< a controller's signals() table (catalog.hpp): dicts name, unit, doc
  std::function<py::object(const py::object& model, const py::dict& kw)> build;
  std::function<py::dict(long n, const py::dict& kw)> check;
};

/// Every bound kind, by group and then in declaration order.
std::vector<Entry>& registry();
const Entry& find_entry(const std::string& group, const std::string& name);

/// Raises nrplanar.ParameterError (a ValueError) with .kind, .field and .index from a C++ ParameterError.
[[noreturn]] void raise_parameter_error(const std::string& title, const ParameterError& e);
/// Raises a Python exception of `type` (TypeError, ValueError) with .kind and .field, for a value that cannot be
/// converted at all (a string for a number, a wrong shape).
[[noreturn]] void raise_field_error(PyObject* type, const std::string& title, const std::string& field,
                                    const std::string& message);

/// A criterion given as None, a built criterion, a name or a dict {"kind": name, ...}: the gradient function for
/// a null-space term and the canonical description (None, or the dict) for the controller's parameters.
struct CriterionValue {
  std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)> gradient;
  py::object spec = py::none();
};
CriterionValue criterion_value(py::handle v, const Context& ctx, const std::string& name);

/// A task given as None, a built task or a dict {"kind": name, ...}: the function for a controller's task field and
/// its canonical description (None, or the dict). Errors name the field ("secondary: LineTask: x1: needed").
struct TaskValue {
  TaskParameter<double> fn;
  py::object spec = py::none();
};
TaskValue task_value(py::handle v, const std::string& name);

/// Obstacles given as a list of obstacles (nrplanar.Circle, Segment, Polygon) or dicts {"kind": "circle", ...} with
/// the obstacle's fields: the World, every error naming the obstacle ("obstacles[2] (circle): radius: ...").
World<double> world_value(py::handle v, const std::string& name);
/// A World as a list of obstacle dicts, its canonical form for run files, metadata and reprs.
py::list world_to_python(const World<double>& world);

namespace convert {

/// One field's value from Python into the C++ member, by the member's catalog type. `name` is "Kind.field".
template <typename Row, typename T>
void from_python(const Row& row, T& member, py::handle v, const Context& ctx, py::dict& specs) {
  constexpr catalog::Type type = catalog::type_of<T>();
  const std::string name = row.name;
  if constexpr (type == catalog::Type::number) {
    member = T(real_number(v, name));
  } else if constexpr (type == catalog::Type::integer) {
    member = static_cast<T>(whole_number(v, name));
  } else if constexpr (type == catalog::Type::flag) {
    if (!PyBool_Check(v.ptr())) throw py::type_error(name + ": expected True or False, got " + describe(v));
    member = v.cast<bool>();
  } else if constexpr (type == catalog::Type::choice) {
    if (!py::isinstance<py::str>(v)) throw py::type_error(name + ": expected one of " + row.choices + ", got " + describe(v));
    catalog::set_choice(row, member, v.cast<std::string>());
  } else if constexpr (type == catalog::Type::criterion) {
    CriterionValue c = criterion_value(v, ctx, name);
    member = c.gradient;
    specs[row.name] = c.spec;
  } else if constexpr (type == catalog::Type::task) {
    TaskValue t = task_value(v, name);
    member = std::move(t.fn);
    specs[row.name] = t.spec;
  } else if constexpr (type == catalog::Type::obstacles) {
    static_assert(std::is_same_v<T, World<double>>, "obstacles are bound on double");
    member = world_value(v, name);
  } else if constexpr (type == catalog::Type::numbers) {
    const py::array_t<double> a = real_array(v, name);
    if (a.ndim() != 1) throw py::value_error(name + ": expected a list of numbers, got shape " + shape_text(a));
    member.assign(a.data(), a.data() + a.size());
  } else {  // point, joints, points, matrix: Eigen members
    const py::array_t<double> a = real_array(v, name);
    using S = typename T::Scalar;
    auto to = [&](long rows, long cols, auto&& at) {
      member.resize(rows, cols);
      for (long i = 0; i < rows; ++i)
        for (long j = 0; j < cols; ++j) member(i, j) = S(at(i, j));
    };
    const double* d = a.data();
    if constexpr (type == catalog::Type::point) {
      if (a.ndim() != 1 || a.shape(0) != 2) throw py::value_error(name + ": expected 2 numbers (x, y), got shape " + shape_text(a));
      to(2, 1, [&](long i, long) { return d[i]; });
    } else if constexpr (type == catalog::Type::joints) {
      if (a.ndim() != 1 || (ctx.n >= 0 && a.shape(0) != ctx.n))
        throw py::value_error(name + ": expected shape (" + (ctx.n >= 0 ? std::to_string(ctx.n) : "n") +
                              ",), one entry per joint, got " + shape_text(a));
      to(a.shape(0), 1, [&](long i, long) { return d[i]; });
    } else if constexpr (type == catalog::Type::points) {
      if (a.size() == 0) return member.resize(2, 0);  // no points: "needed", if they are
      if (a.ndim() != 2 || a.shape(1) != 2)
        throw py::value_error(name + ": expected points of shape (m, 2), got " + shape_text(a));
      to(2, a.shape(0), [&](long i, long j) { return d[2 * j + i]; });  // stored 2 x m: a point per column
    } else {  // matrix: a number (b I), n numbers (a diagonal) or n x n
      const long n = ctx.n >= 0 ? ctx.n : (a.ndim() == 2 ? a.shape(0) : a.ndim() == 1 ? a.shape(0) : 1);
      if (a.ndim() == 0) to(n, n, [&](long i, long j) { return i == j ? d[0] : 0.0; });
      else if (a.ndim() == 1 && a.shape(0) == n) to(n, n, [&](long i, long j) { return i == j ? d[i] : 0.0; });
      else if (a.ndim() == 2 && a.shape(0) == n && a.shape(1) == n) to(n, n, [&](long i, long j) { return d[i * n + j]; });
      else
        throw py::value_error(name + ": expected a number, shape (" + std::to_string(n) + ",) or (" + std::to_string(n) +
                              ", " + std::to_string(n) + "), got " + shape_text(a));
    }
  }
}

/// One member as a plain Python value (lists, not arrays: these go to run files, metadata and reprs).
template <typename Row, typename T>
py::object to_python(const Row& row, const T& member) {
  constexpr catalog::Type type = catalog::type_of<T>();
  if constexpr (type == catalog::Type::number) {
    return py::float_(value_of(member));
  } else if constexpr (type == catalog::Type::integer) {
    return py::int_(member);
  } else if constexpr (type == catalog::Type::flag) {
    return py::bool_(member);
  } else if constexpr (type == catalog::Type::choice) {
    return py::str(catalog::choice_text(row, member));
  } else if constexpr (type == catalog::Type::criterion || type == catalog::Type::task) {
    return py::none();  // the description is kept beside the parameters (see Params::specs)
  } else if constexpr (type == catalog::Type::obstacles) {
    return world_to_python(member);
  } else if constexpr (type == catalog::Type::numbers) {
    return py::cast(member);
  } else if constexpr (type == catalog::Type::point || type == catalog::Type::joints) {
    if (member.size() == 0) return py::none();
    py::list out;
    for (Eigen::Index i = 0; i < member.size(); ++i) out.append(value_of(member(i)));
    return std::move(out);
  } else if constexpr (type == catalog::Type::points) {
    if (member.size() == 0) return py::none();
    py::list out;
    for (Eigen::Index j = 0; j < member.cols(); ++j) {
      py::list point;
      point.append(value_of(member(0, j)));
      point.append(value_of(member(1, j)));
      out.append(point);
    }
    return std::move(out);
  } else {
    if (member.size() == 0) return py::none();
    py::list out;
    for (Eigen::Index i = 0; i < member.rows(); ++i) {
      py::list row_list;
      for (Eigen::Index j = 0; j < member.cols(); ++j) row_list.append(value_of(member(i, j)));
      out.append(row_list);
    }
    return std::move(out);
  }
}

}  // namespace convert

/// A kind's parameters from Python keywords: the defaults of P, then every given keyword converted by its row's
/// type and checked by catalog::check. Unknown keywords raise TypeError listing the allowed ones; a value that
/// fails its check raises nrplanar.ParameterError naming the kind, the field and the entry, and one of the wrong
/// type or shape a TypeError or ValueError with the same .kind and .field. None leaves a field at its default
/// (a required field must be given). `specs` receives the canonical description of criterion and task fields.
template <typename P>
P params_from(const py::dict& kw, const Context& ctx, py::dict& specs) {
  const std::string title = P::kind.title;
  std::vector<std::string> names;
  std::apply([&](const auto&... row) { (names.emplace_back(row.name), ...); }, P::fields());
  for (auto item : kw) {
    const std::string key = py::str(item.first);
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      std::string allowed;
      for (const auto& s : names) allowed += (allowed.empty() ? "" : ", ") + s;
      throw py::type_error(title + "() got an unexpected keyword argument '" + key + "'; its parameters: " +
                           (allowed.empty() ? "none" : allowed));
    }
  }
  P p;
  catalog::for_each_field(p, [&](const auto& row, auto& member) {
    constexpr catalog::Type type = catalog::type_of<std::decay_t<decltype(member)>>();
    constexpr bool described = type == catalog::Type::criterion || type == catalog::Type::task;
    const bool given = kw.contains(row.name) && !kw[py::str(row.name)].is_none();
    if (!given) {
      if (described) specs[row.name] = py::none();
      if (row.flags & catalog::required) raise_parameter_error(title, ParameterError(row.name, std::string(row.name) + ": needed"));
      return;
    }
    try {
      convert::from_python(row, member, kw[py::str(row.name)], ctx, specs);
    } catch (const py::type_error& e) {
      raise_field_error(PyExc_TypeError, title, row.name, e.what());
    } catch (const py::value_error& e) {
      raise_field_error(PyExc_ValueError, title, row.name, e.what());
    } catch (const ParameterError& e) {
      raise_parameter_error(title, e);
    }
  });
  try {
    catalog::check(p, ctx.n);
  } catch (const ParameterError& e) {
    raise_parameter_error(title, e);
  }
  return p;
}

/// Positional arguments and keywords as one dict of keywords, the positional ones taking P's fields in table
/// order (Python's own rules: TypeError for too many arguments or for a parameter given twice).
template <typename P>
py::dict keywords_of(const py::args& args, const py::kwargs& kw) {
  std::vector<const char*> names;
  std::apply([&](const auto&... row) { (names.push_back(row.name), ...); }, P::fields());
  if (args.size() > names.size())
    throw py::type_error(std::string(P::kind.title) + "() takes at most " + std::to_string(names.size()) +
                         " arguments, got " + std::to_string(args.size()));
  py::dict out;
  for (std::size_t i = 0; i < args.size(); ++i) out[names[i]] = args[i];
  for (auto item : kw) {
    if (out.contains(item.first))
      throw py::type_error(std::string(P::kind.title) + "() got multiple values for argument '" +
                           std::string(py::str(item.first)) + "'");
    out[item.first] = item.second;
  }
  return out;
}

/// The parameters as a dict of plain Python values, in table order (criterion and task fields from `specs`).
template <typename P>
py::dict params_to_python(const P& p, const py::dict& specs) {
  py::dict out;
  catalog::for_each_field(p, [&](const auto& row, const auto& member) {
    constexpr catalog::Type type = catalog::type_of<std::decay_t<decltype(member)>>();
    if constexpr (type == catalog::Type::criterion || type == catalog::Type::task)
      out[row.name] = specs.contains(row.name) ? py::object(specs[py::str(row.name)]) : py::object(py::none());
    else
      out[row.name] = convert::to_python(row, member);
  });
  return out;
}

/// P's table as a list of dicts, with the default of every field that has one.
template <typename P>
py::list table() {
  py::list out;
  const P defaults{};
  catalog::for_each_field(defaults, [&](const auto& row, const auto& member) {
    using T = std::decay_t<decltype(member)>;
    constexpr catalog::Type type = catalog::type_of<T>();
    py::dict f;
    f["name"] = row.name;
    f["type"] = catalog::type_name(type);
    f["unit"] = row.unit;
    f["doc"] = row.doc;
    f["range"] = py::make_tuple(row.range.lo, row.range.hi, row.range.lo_open, row.range.hi_open);
    f["range_text"] = row.range.text();
    py::list choices;
    if (type == catalog::Type::choice) {
      std::string all = row.choices;
      for (std::size_t start = 0, bar;; start = bar + 1) {
        bar = all.find('|', start);
        choices.append(all.substr(start, bar == std::string::npos ? std::string::npos : bar - start));
        if (bar == std::string::npos) break;
      }
    }
    f["choices"] = choices;
    f["required"] = bool(row.flags & catalog::required);
    f["from_tip"] = bool(row.flags & catalog::from_tip);
    f["from_world"] = bool(row.flags & catalog::from_world);
    f["default"] = (row.flags & catalog::required) ? py::object(py::none()) : convert::to_python(row, member);
    out.append(f);
  });
  return out;
}

/// The static description of P's kind in `group`, without builder and checker.
template <typename P>
Entry entry(const std::string& group) {
  Entry e;
  e.group = group;
  e.name = P::kind.name;
  e.title = P::kind.title;
  e.summary = P::kind.summary;
  e.follows_task = P::kind.flags & catalog::follows_task;
  e.kinematic = P::kind.flags & catalog::velocity_level;
  e.fields = table<P>();
  e.check = [](long n, const py::dict& kw) {
    py::dict specs;
    Context ctx;
    ctx.n = n;
    return params_to_python(params_from<P>(kw, ctx, specs), specs);
  };
  return e;
}

}  // namespace nrplanar::python
