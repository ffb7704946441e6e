// A job's option table (workflow/option_table.h) as keyword arguments: each
// entry of the call's scope is one keyword, converted by the entry's kind
// and set through the table's own setter, as apps/option_flags.h does for
// flags. An unknown keyword is a TypeError, as for any Python function; a
// value of the wrong type a TypeError, a bad value a ValueError naming the
// keyword. Internal to the module.
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "binding.h"
#include "dockbench/workflow/option_table.h"

namespace dockbench::python {

namespace internal {

inline std::string TypeName(const py::handle& value) {
  return py::str(py::type::handle_of(value).attr("__name__"));
}

[[noreturn]] inline void WrongType(const std::string& keyword, const char* expected,
                                   const py::handle& value) {
  throw py::type_error(keyword + ": expected " + expected + ", got " + TypeName(value));
}

// An int or anything with __index__ (numpy's integers); bool is an int to
// Python, and as a number a mistake.
inline bool IsInteger(const py::handle& v) {
  return !py::isinstance<py::bool_>(v) && PyIndex_Check(v.ptr());
}

inline int IntOf(const std::string& keyword, const py::handle& v) {
  if (!IsInteger(v)) WrongType(keyword, "an int", v);
  const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
  if (!i) throw py::error_already_set();
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow != 0 || x < std::numeric_limits<int>::min() ||
      x > std::numeric_limits<int>::max())
    Fail(keyword + ": " + std::string(py::str(v)) + " is out of range");
  return static_cast<int>(x);
}

// An int (or numpy integer) in [0, 2^64 - 1]: a seed.
inline std::uint64_t SeedOf(const std::string& keyword, const py::handle& v) {
  if (!IsInteger(v)) WrongType(keyword, "an int", v);
  const py::int_ i = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
  if (!i) throw py::error_already_set();
  const unsigned long long x = PyLong_AsUnsignedLongLong(i.ptr());
  if (x == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();
    Fail(keyword + ": expected an integer in [0, 2^64 - 1], got " +
         std::string(py::str(v)));
  }
  return static_cast<std::uint64_t>(x);
}

// A float, an int or a numpy number; not a bool, a str (float("3") would
// parse it) or a complex.
inline double RealOf(const std::string& keyword, const py::handle& v) {
  if (py::isinstance<py::bool_>(v) || py::isinstance<py::str>(v) ||
      py::isinstance<py::bytes>(v) || PyComplex_Check(v.ptr()) ||
      !(PyFloat_Check(v.ptr()) || IsInteger(v) ||
        PyObject_HasAttrString(v.ptr(), "__float__")))
    WrongType(keyword, "a number", v);
  const double x = PyFloat_AsDouble(v.ptr());
  if (x == -1.0 && PyErr_Occurred()) throw py::error_already_set();
  if (!std::isfinite(x)) Fail(keyword + ": not a finite number");
  return x;
}

template <class Options>
workflow::OptionValue ValueOf(const workflow::OptionEntry<Options>& e,
                              const py::handle& v) {
  using workflow::OptionKind;
  switch (e.kind) {
    case OptionKind::kSwitch:
      if (!py::isinstance<py::bool_>(v)) WrongType(e.keyword, "True or False", v);
      return v.cast<bool>();
    case OptionKind::kInt:
      return IntOf(e.keyword, v);
    case OptionKind::kReal:
      return RealOf(e.keyword, v);
    case OptionKind::kSeed:
      return SeedOf(e.keyword, v);
    case OptionKind::kText:
    case OptionKind::kChoice:
      if (!py::isinstance<py::str>(v)) WrongType(e.keyword, "a str", v);
      return v.cast<std::string>();
    case OptionKind::kInts:
    case OptionKind::kReals: {
      if (py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v) ||
          !PySequence_Check(v.ptr()))
        WrongType(e.keyword, "a sequence of numbers", v);
      // As a list: a numpy array of no dimension is refused here (TypeError),
      // not indexed into.
      const py::list items(py::reinterpret_borrow<py::object>(v));
      std::vector<int> ints;
      std::vector<double> reals;
      for (const py::handle item : items) {
        if (e.kind == OptionKind::kInts) {
          ints.push_back(IntOf(e.keyword, item));
        } else {
          reals.push_back(RealOf(e.keyword, item));
        }
      }
      if (e.kind == OptionKind::kInts) return ints;
      return reals;
    }
  }
  Fail(e.keyword + ": an option of an unknown kind");
}

}  // namespace internal

// Sets `options` from the call's keyword arguments of `scope`; None leaves
// an option as it is (its default). `function` names the call in a
// TypeError for an unknown keyword.
template <class Options>
void ApplyKeywords(const workflow::OptionTable<Options>& table,
                   workflow::OptionScope scope, const py::kwargs& kwargs,
                   const std::string& function, Options* options) {
  for (const auto& [key, value] : kwargs) {
    const std::string keyword = py::str(key);
    const workflow::OptionEntry<Options>* entry = nullptr;
    for (const auto& e : table)
      if (e.keyword == keyword && (e.scope & scope) != 0) entry = &e;
    if (!entry)
      throw py::type_error(function + "() got an unexpected keyword argument '" +
                           keyword + "'");
    if (value.is_none()) continue;
    std::string error;
    if (!workflow::ApplyOption(*entry, internal::ValueOf(*entry, value), true, options,
                               &error))
      Fail(error);
  }
}

// The keywords of `scope` as a signature's tail and a docstring's lines:
// "name=default: help" each, the defaults as the command line prints them.
template <class Options>
std::string KeywordDoc(const workflow::OptionTable<Options>& table,
                       workflow::OptionScope scope) {
  const Options defaults{};
  std::string doc;
  for (const auto& e : table) {
    if ((e.scope & scope) == 0) continue;
    std::string shown;
    if (!e.has_default) {
      shown = "None";
    } else if (e.kind == workflow::OptionKind::kSwitch) {
      shown = std::get<bool>(e.get(defaults)) ? "True" : "False";
    } else {
      shown = workflow::OptionValueText(e.get(defaults));
      if (shown.empty())
        shown = "None";
      else if (e.kind == workflow::OptionKind::kText ||
               e.kind == workflow::OptionKind::kChoice)
        shown = "'" + shown + "'";
    }
    doc += "  " + e.keyword + "=" + shown + " (" + e.flag + "): " + e.help + "\n";
  }
  return doc;
}

// The table as Python sees it: a list of dicts (flag, keyword, help, the
// default as the command line prints it, and the names of the runs it acts
// in).
template <class Options>
py::list OptionTableList(
    const workflow::OptionTable<Options>& table,
    const std::vector<std::pair<workflow::OptionScope, const char*>>& runs) {
  py::list out;
  const Options defaults{};
  for (const auto& e : table) {
    py::list in;
    for (const auto& [scope, name] : runs)
      if (e.scope & scope) in.append(name);
    out.append(py::dict(
        py::arg("flag") = e.flag, py::arg("keyword") = e.keyword,
        py::arg("help") = e.help,
        py::arg("default") =
            e.has_default ? workflow::OptionValueText(e.get(defaults)) : std::string(),
        py::arg("runs") = in));
  }
  return out;
}

}  // namespace dockbench::python
