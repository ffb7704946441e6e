#include "dockbench/track/smoother.h"

#include <Eigen/Cholesky>

#include "motion.h"

namespace dockbench::track {
namespace {

// The consider analysis's share of the layout's error (tracker.h): the
// smoothed pose owes about what the update owed to the lights' offsets
// (both weigh the same biased pixels), so the smoothed state states its own
// covariance plus the update's share. Conservative by the layout term the
// filter's covariance already carries as white noise.
void AddLayoutShare(const TrackState& updated, TrackState* s) {
  if (updated.layout_sensitivity.cols() == 0) return;
  s->noise_covariance = s->covariance;
  if (s != &updated) s->layout_sensitivity = updated.layout_sensitivity;
}

// One Rauch-Tung-Striebel step: record r's update corrected by the smoothed
// state of the later record of its track.
TrackState SmoothStep(const TrackRecord& r, const TrackRecord& later,
                      const TrackState& smoothed_later) {
  // G = P+_k F^T (P-_{k+1})^-1, by a solve with the symmetric P-.
  const Eigen::LDLT<StateMatrix> ldlt(later.predicted.covariance);
  const StateMatrix G = ldlt.solve(later.transition * r.updated.covariance).transpose();
  TrackState s = internal::Retract(
      r.updated, G * internal::Difference(smoothed_later, later.predicted));
  const StateMatrix P =
      r.updated.covariance +
      G * (smoothed_later.covariance - later.predicted.covariance) * G.transpose();
  s.covariance = 0.5 * (P + P.transpose());
  AddLayoutShare(r.updated, &s);
  return s;
}

// The backward pass over records n-1 .. 0: get(k) reads record k, put(k, s)
// takes its smoothed state (nullopt for a skipped record). The later record
// of a track and its smoothed state are all it keeps.
bool Backward(
    std::size_t n, const std::function<bool(std::size_t, TrackRecord*)>& get,
    const std::function<bool(std::size_t, const std::optional<TrackState>&)>& put) {
  std::optional<TrackRecord> later;
  std::optional<TrackState> smoothed_later;
  for (std::size_t k = n; k-- > 0;) {
    TrackRecord r;
    if (!get(k, &r)) return false;
    std::optional<TrackState> s;
    if (!r.skipped) {
      s = later ? SmoothStep(r, *later, *smoothed_later) : r.updated;
      if (!later) AddLayoutShare(r.updated, &*s);
    }
    if (!put(k, s)) return false;
    if (r.skipped || r.starts_segment) {
      later.reset();
      smoothed_later.reset();
    } else {
      later = r;
      smoothed_later = s;
    }
  }
  return true;
}

}  // namespace

std::vector<std::optional<TrackState>> Smooth(const std::vector<TrackRecord>& records) {
  std::vector<std::optional<TrackState>> out(records.size());
  Backward(
      records.size(),
      [&](std::size_t k, TrackRecord* r) {
        *r = records[k];
        return true;
      },
      [&](std::size_t k, const std::optional<TrackState>& s) {
        out[k] = s;
        return true;
      });
  return out;
}

bool SmoothHistory(const TrackHistory& history, const SmoothedVisit& visit,
                   std::string* error) {
  // The smoothed states, written at their record's place as the backward
  // pass makes them, then read in order: a flag and a state's doubles.
  auto states = TrackHistory::Open(history.state_size(), error);
  if (!states) return false;
  const auto as_record = [](const std::optional<TrackState>& s) {
    TrackRecord r;
    r.skipped = !s;
    if (s) r.updated = *s;
    return r;
  };
  // The backward pass appends to `states` in reverse order: record n-1 - j
  // is at j.
  const std::size_t n = history.size();
  if (!Backward(
          n, [&](std::size_t k, TrackRecord* r) { return history.Get(k, r); },
          [&](std::size_t, const std::optional<TrackState>& s) {
            return states->Add(as_record(s));
          })) {
    *error = "the track's history could not be read back or written";
    return false;
  }
  for (std::size_t k = 0; k < n; ++k) {
    TrackRecord r;
    if (!states->Get(n - 1 - k, &r)) {
      *error = "the smoothed states could not be read back";
      return false;
    }
    // The file keeps a state's layout share, not its noise part, which for
    // a smoothed state is its covariance (AddLayoutShare).
    if (!r.skipped) AddLayoutShare(r.updated, &r.updated);
    visit(k, r.skipped ? std::nullopt : std::optional<TrackState>(r.updated));
  }
  return true;
}

}  // namespace dockbench::track
