#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <sstream>
#include <vector>

#include "dockbench/io/yaml_fields.h"

namespace dockbench::io::yaml_util {
namespace {

struct TooLarge {};

// Counts the nodes a traversal of the document would visit, an alias
// counting as the whole node it names: the size a billion-laughs file
// expands to, computed from the event stream without expanding it.
class ExpansionCounter : public YAML::EventHandler {
 public:
  explicit ExpansionCounter(std::uint64_t limit) : limit_(limit) {}
  std::uint64_t total() const { return total_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t anchor) override { Leaf(anchor); }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    Leaf(anchor);
  }
  void OnAlias(const YAML::Mark&, YAML::anchor_t anchor) override {
    Add(anchor < sizes_.size() ? sizes_[anchor] : 1);
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Begin(anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Begin(anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Open {
    std::uint64_t size;
    YAML::anchor_t anchor;
  };
  void Record(YAML::anchor_t anchor, std::uint64_t size) {
    if (anchor == YAML::NullAnchor) return;
    if (anchor >= sizes_.size()) sizes_.resize(anchor + 1, 1);
    sizes_[anchor] = size;
  }
  // Until it closes, an anchored collection counts as endless: an alias
  // inside it names the node itself, and the loaders' walk never ends.
  void Begin(YAML::anchor_t anchor) {
    Record(anchor, limit_ + 1);
    open_.push_back({1, anchor});
  }
  void Leaf(YAML::anchor_t anchor) {
    Record(anchor, 1);
    Add(1);
  }
  void Close() {
    if (open_.empty()) return;
    const Open done = open_.back();
    open_.pop_back();
    Record(done.anchor, done.size);
    Add(done.size);
  }
  // Saturating at the limit: the sizes of nested aliases multiply.
  void Add(std::uint64_t n) {
    std::uint64_t& into = open_.empty() ? total_ : open_.back().size;
    into = std::min(into + std::min(n, limit_), limit_ + 1);
    if (total_ > limit_ || into > limit_) throw TooLarge{};
  }

  std::uint64_t limit_, total_ = 0;
  std::vector<Open> open_;
  std::vector<std::uint64_t> sizes_;  // by anchor id: the node's expanded size
};

}  // namespace

bool ExpandsWithin(const std::string& text, std::uint64_t limit) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  ExpansionCounter counter(limit);
  try {
    while (parser.HandleNextDocument(counter)) {
    }
  } catch (const TooLarge&) {
    return false;
  }
  return true;
}

}  // namespace dockbench::io::yaml_util
