// Layout design from Python: `design_layout` (`dockbench layout design`),
// in this process or with its starts and finalists on a Dask cluster. Each
// start and each finalist is a pure function of the problem and its index
// (dockbench/layout/design.h), so a cluster's result is the same as one
// process's for the same seed; the problem travels to the workers as the
// texts of its files (pickle).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "binding.h"
#include "dockbench/layout/design.h"
#include "dockbench/layout/design_json.h"
#include "dockbench/layout/design_spec.h"

using namespace pybind11::literals;

namespace dockbench::python {
namespace {

using layout::DesignCandidate;
using layout::DesignProblem;

DesignCandidate CandidateOf(const std::string& json) {
  std::string error;
  auto c = layout::ParseDesignCandidateJson(json, &error);
  if (!c) Fail(error);
  return *c;
}

// A candidate from outside (check_design_finalist's argument): a layout
// the problem could have made, so that its Monte Carlo is bounded as the
// search's own.
DesignCandidate CheckedCandidateOf(const DesignProblem& p, const std::string& json) {
  DesignCandidate c = CandidateOf(json);
  std::string error;
  if (c.placed && !c.layout.Validate(&error)) Fail("candidate_json: " + error);
  const int n = static_cast<int>(c.layout.landmarks.size());
  if (c.placed && c.start_index >= 0 &&
      (n != c.num_lights || n < p.spec.min_lights || n > p.spec.max_lights))
    Fail("candidate_json: " + std::to_string(n) +
         " lights, not a candidate of this spec");
  if (c.placed && n > layout::kMaxDesignLights)
    Fail("candidate_json: more than " + std::to_string(layout::kMaxDesignLights) +
         " lights");
  return c;
}

// A Dask client, or something that is not one named as such before any work.
void CheckClient(const py::object& client) {
  for (const char* method : {"scatter", "map", "gather"})
    if (!py::hasattr(client, method) || !PyCallable_Check(client.attr(method).ptr()))
      throw py::type_error(
          "client: expected a dask.distributed Client (with scatter, map and gather)");
}

py::dict ResultDict(const DesignProblem& problem, const layout::DesignResult& result) {
  py::dict d = py::module_::import("json").attr("loads")(
      layout::DesignResultJson(problem, result));
  if (result.best()) d["best_layout"] = py::cast(result.best()->layout);
  return d;
}

// A task a worker runs: a pybind11 function cannot be pickled (cloudpickle
// meets its capsule), an instance of a module class can, by reference.
struct DesignTask {
  bool finalist = false;  // false: a start (problem, num_lights, start_index)
};

// One start and one finalist, as design_start and check_design_finalist
// take them and as the workers run them.
std::string StartJson(const DesignProblem& p, int num_lights, int start_index) {
  if (num_lights < p.spec.min_lights || num_lights > p.spec.max_lights)
    Fail("design_start: num_lights outside the spec's lights");
  if (start_index < 0) Fail("design_start: start_index must be >= 0");
  py::gil_scoped_release release;
  return layout::DesignCandidateJson(layout::RunDesignStart(p, num_lights, start_index));
}

std::string FinalistJson(const DesignProblem& p, const std::string& candidate_json) {
  DesignCandidate c = CheckedCandidateOf(p, candidate_json);
  py::gil_scoped_release release;
  return layout::DesignCandidateJson(layout::CheckFinalist(p, std::move(c), 1));
}

// `task` over the argument lists on the client's workers, the problem sent
// once; the candidates back in order.
std::vector<DesignCandidate> MapOnClient(const py::object& client,
                                         const py::object& shared, bool finalist,
                                         const py::list& a, const py::list& b) {
  py::list problems;
  for (std::size_t i = 0; i < a.size(); ++i) problems.append(shared);
  const py::object task = py::cast(DesignTask{finalist});
  const py::list done =
      finalist
          ? client.attr("gather")(client.attr("map")(task, problems, a, "pure"_a = false))
          : client.attr("gather")(
                client.attr("map")(task, problems, a, b, "pure"_a = false));
  std::vector<DesignCandidate> out;
  for (const auto& j : done) out.push_back(CandidateOf(j.cast<std::string>()));
  return out;
}

// The search's starts and finalists as Dask tasks (RunLayoutDesign's
// run_starts and check_finalists); the rest is RunLayoutDesign's own.
layout::DesignOptions ClientOptions(const py::object& self, const py::object& client) {
  const py::object shared = client.attr("scatter")(self, "broadcast"_a = true);
  layout::DesignOptions options;
  options.run_starts = [client, shared](const std::vector<std::pair<int, int>>& tasks) {
    py::list ns, ks;
    for (const auto& [n, k] : tasks) ns.append(n), ks.append(k);
    return MapOnClient(client, shared, false, ns, ks);
  };
  options.check_finalists = [client,
                             shared](const std::vector<DesignCandidate>& finalists) {
    py::list jsons;
    for (const auto& c : finalists) jsons.append(layout::DesignCandidateJson(c));
    return MapOnClient(client, shared, true, jsons, py::list());
  };
  return options;
}

DesignProblem ProblemOf(const py::object& spec, py::object* self) {
  if (py::isinstance<DesignProblem>(spec)) {
    *self = spec;
    return spec.cast<DesignProblem>();
  }
  const std::string path = py::str(py::module_::import("os").attr("fspath")(spec));
  std::string error;
  auto p = layout::ReadDesignProblem(path, &error);
  if (!p) Fail(error);
  *self = py::cast(*p);
  return *p;
}

}  // namespace

void BindDesign(py::module_& m) {
  py::class_<DesignProblem>(
      m, "LayoutDesignProblem",
      "A layout design spec with the camera(s), envelope and start layout it names "
      "(docs/layout-design.md); picklable, so that Dask can send it to workers.")
      .def_static(
          "read",
          [](const py::object& path) {
            py::object self;
            return ProblemOf(path, &self);
          },
          "path"_a, "Reads a spec file (ValueError naming the file and field).")
      .def_property_readonly(
          "starts", [](const DesignProblem& p) { return layout::DesignStarts(p); },
          "The (num_lights, start_index) of every start.")
      .def(py::pickle(
          [](const DesignProblem& p) {
            return py::make_tuple(p.spec_text, p.spec_source, p.camera_texts,
                                  p.envelope_text, p.start_text, p.camera_sources,
                                  p.envelope_source, p.start_source);
          },
          [](const py::tuple& t) {
            if (t.size() != 8) Fail("LayoutDesignProblem: bad pickle state");
            std::string error;
            auto p = layout::ParseDesignProblem(
                t[0].cast<std::string>(), t[1].cast<std::string>(),
                t[2].cast<std::vector<std::string>>(), t[3].cast<std::string>(),
                t[4].cast<std::string>(), &error);
            if (!p) Fail(error);
            p->camera_sources = t[5].cast<std::vector<std::string>>();
            p->envelope_source = t[6].cast<std::string>();
            p->start_source = t[7].cast<std::string>();
            return *p;
          }));
  py::class_<DesignTask>(m, "_DesignTask",
                         "A design_layout task for a Dask worker (picklable).")
      .def(
          "__call__",
          [](const DesignTask& t, const DesignProblem& p, const py::object& a,
             const py::object& b) -> std::string {
            return t.finalist ? FinalistJson(p, a.cast<std::string>())
                              : StartJson(p, a.cast<int>(), b.cast<int>());
          },
          "problem"_a, "a"_a, "b"_a = py::none())
      .def(py::pickle([](const DesignTask& t) { return py::make_tuple(t.finalist); },
                      [](const py::tuple& t) { return DesignTask{t[0].cast<bool>()}; }));
  m.def("design_start", &StartJson, "problem"_a, "num_lights"_a, "start_index"_a,
        "One start of the search (a Dask task): its candidate as JSON.");
  m.def("check_design_finalist", &FinalistJson, "problem"_a, "candidate_json"_a,
        "A finalist's Monte Carlo (a Dask task): the candidate as JSON with it.");
  m.def(
      "design_layout",
      [](const py::object& spec, const py::object& client, int threads) {
        if (threads < 0 || threads > 1024) Fail("threads: must be in [0, 1024]");
        if (!client.is_none()) CheckClient(client);
        py::object self;
        const DesignProblem problem = ProblemOf(spec, &self);
        layout::DesignResult result;
        if (client.is_none()) {
          py::gil_scoped_release release;
          layout::DesignOptions options;
          options.threads = threads;
          result = layout::RunLayoutDesign(problem, options);
        } else {
          // The client's callbacks are Python: the lock stays held.
          result = layout::RunLayoutDesign(problem, ClientOptions(self, client));
        }
        return ResultDict(problem, result);
      },
      "spec"_a, "client"_a = py::none(), "threads"_a = 0,
      "design_layout(spec, client=None, threads=0): `dockbench layout design` on a "
      "spec file (or a LayoutDesignProblem). With a dask.distributed Client the starts "
      "and finalists run on its workers; the result is the same for the same seed. "
      "Returns design.json's dict plus 'best_layout' (a Layout).");
}

}  // namespace dockbench::python
