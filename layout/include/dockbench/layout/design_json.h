// A design's candidates and result as JSON: design.json, the Python
// module's dicts, and what a Dask worker sends back. A candidate's numbers
// are written with every digit (nlohmann's round trip), so one read back is
// the candidate that was written: a distributed search assembles the same
// result as one process.
#pragma once

#include <optional>
#include <string>

#include "dockbench/layout/design.h"

namespace dockbench::layout {

std::string DesignCandidateJson(const DesignCandidate& candidate);
std::optional<DesignCandidate> ParseDesignCandidateJson(const std::string& text,
                                                        std::string* error);
// design.json: the problem's names, the budget, every ranked candidate, the
// start layout's and the best per number of lights.
std::string DesignResultJson(const DesignProblem& problem, const DesignResult& result);

}  // namespace dockbench::layout
