#include "app/config/yaml_load.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstring>
#include <istream>
#include <map>
#include <streambuf>
#include <string_view>
#include <vector>

#include "app/config/validate.hpp"

namespace forcelab::app {

namespace {

std::atomic<YamlStopCheck> g_stop{nullptr};

bool stopRequested() noexcept {
  const YamlStopCheck f = g_stop.load(std::memory_order_relaxed);
  return f != nullptr && f();
}

/// Why the parse ended early (thrown from the stream or the builder, caught in loadYamlText).
struct Abort {
  int line = 0;  // 1-based, 0: none
  std::string message;
};

/// The text as a stream for yaml-cpp, handed out 2 KiB at a time: each block first asks the stop
/// check, so a long token (a huge comment or scalar, which gives no event) ends at once too.
class StopCheckingBuf final : public std::streambuf {
 public:
  explicit StopCheckingBuf(std::string_view text) : text_(text) {}

 protected:
  int_type underflow() override {
    if (gptr() != nullptr && gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (stopRequested()) throw Abort{0, "interrupted by a stop signal while reading the YAML"};
    if (pos_ >= text_.size()) return traits_type::eof();
    const std::size_t k = std::min(kBlock, text_.size() - pos_);
    // The get area is only read (putback of the same character moves back in it).
    char* base = const_cast<char*>(text_.data());
    setg(base + (pos_ > 0 ? pos_ - 1 : 0), base + pos_, base + pos_ + k);
    pos_ += k;
    return traits_type::to_int_type(*gptr());
  }

 private:
  static constexpr std::size_t kBlock = 2048;
  std::string_view text_;
  std::size_t pos_ = 0;
};

std::string lineTag(int line) { return "!@" + std::to_string(line); }

/// Builds YAML::Nodes from the parser's events through the public API (what yaml-cpp's own
/// NodeBuilder does with its internals), counting every node with aliases expanded.
class Builder final : public YAML::EventHandler {
 public:
  Builder(const YamlLimits& lim, std::size_t max_nodes) : lim_(lim), max_nodes_(max_nodes) {}

  YAML::Node root() const { return root_; }
  bool done() const { return done_; }
  std::size_t furthest() const { return furthest_; }  // byte offset of the last event

  void OnDocumentStart(const YAML::Mark& m) override { see(m); }
  void OnDocumentEnd() override { done_ = true; }

  void OnNull(const YAML::Mark& m, YAML::anchor_t anchor) override {
    see(m);
    add(YAML::Node(YAML::NodeType::Null), m, anchor, 1);
  }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    see(m);
    add(YAML::Node(value), m, anchor, 1);
  }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t anchor) override {
    see(m);
    if (!lim_.aliases) refuseAnchors(m);
    const auto it = anchors_.find(anchor);
    if (it == anchors_.end()) throw Abort{m.line + 1, "found an alias to no anchor"};
    if (it->second.open)
      throw Abort{m.line + 1,
                  "found an alias to a collection that contains it; allowed aliases to nodes "
                  "that are complete"};
    attach(it->second.node, it->second.weight);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(YAML::Node(YAML::NodeType::Sequence), m, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(YAML::Node(YAML::NodeType::Map), m, anchor, true);
  }
  void OnMapEnd() override { close(); }
  void OnAnchor(const YAML::Mark& m, const std::string&) override {
    if (!lim_.aliases) refuseAnchors(m);
  }

 private:
  struct Open {
    YAML::Node node;
    bool map = false;
    bool have_key = false;
    YAML::Node key;
    std::size_t weight = 1;  // the collection itself and everything in it so far
    YAML::anchor_t anchor = YAML::NullAnchor;
  };
  struct Anchored {
    YAML::Node node;
    std::size_t weight = 1;
    bool open = true;
  };

  [[noreturn]] void refuseAnchors(const YAML::Mark& m) const {
    throw Abort{0, "found an anchor or alias (&name, *name) at column " +
                       std::to_string(m.column + 1) +
                       "; allowed a plain YAML value (no anchors or aliases)"};
  }

  void see(const YAML::Mark& m) {
    if (stopRequested()) throw Abort{0, "interrupted by a stop signal while reading the YAML"};
    if (m.pos >= 0) furthest_ = std::max(furthest_, static_cast<std::size_t>(m.pos));
    if (m.line >= 0) line_ = m.line + 1;
  }
  void mark(YAML::Node& n, const YAML::Mark& m) const {
    if (lim_.marks && m.line >= 0) n.SetTag(lineTag(m.line + 1));
  }
  void count(std::size_t w) {
    nodes_ += w;
    if (nodes_ > max_nodes_)
      throw Abort{line_, "found more than " + std::to_string(max_nodes_) +
                             " YAML nodes (values, lists and maps, every alias expanded); allowed "
                             "at most " +
                             std::to_string(max_nodes_)};
  }
  void add(YAML::Node n, const YAML::Mark& m, YAML::anchor_t anchor, std::size_t weight) {
    mark(n, m);
    if (anchor != YAML::NullAnchor) anchors_.emplace(anchor, Anchored{n, weight, false});
    attach(n, weight);
  }
  void open(YAML::Node n, const YAML::Mark& m, YAML::anchor_t anchor, bool map) {
    see(m);
    if (static_cast<int>(stack_.size()) >= lim_.max_nesting)
      throw Abort{m.line + 1, "found collections nested more than " +
                                  std::to_string(lim_.max_nesting) + " deep; allowed at most " +
                                  std::to_string(lim_.max_nesting)};
    mark(n, m);
    count(1);
    if (anchor != YAML::NullAnchor) anchors_.emplace(anchor, Anchored{n, 1, true});
    stack_.push_back(Open{n, map, false, YAML::Node(), 1, anchor});
  }
  void close() {
    Open o = std::move(stack_.back());
    stack_.pop_back();
    if (o.map && o.have_key) o.node.force_insert(o.key, YAML::Node(YAML::NodeType::Null));
    if (const auto a = anchors_.find(o.anchor); a != anchors_.end()) {
      a->second.weight = o.weight;
      a->second.open = false;
    }
    // Its own node was counted at the start, its children as they came.
    place(o.node, o.weight);
  }
  /// A complete node of `weight` joins its parent (or becomes the root).
  void attach(const YAML::Node& n, std::size_t weight) {
    count(weight);
    place(n, weight);
  }
  void place(const YAML::Node& n, std::size_t weight) {
    // reset(), not operator=: YAML::Node's assignment writes into the node it refers to.
    if (stack_.empty()) {
      root_.reset(n);
      return;
    }
    Open& p = stack_.back();
    p.weight += weight;
    if (!p.map) {
      p.node.push_back(n);
    } else if (!p.have_key) {
      p.key.reset(n);
      p.have_key = true;
    } else {
      p.node.force_insert(p.key, n);  // keeps a repeated key: the readers report it
      p.have_key = false;
    }
  }

  const YamlLimits& lim_;
  std::size_t max_nodes_;
  std::size_t nodes_ = 0;
  std::size_t furthest_ = 0;
  int line_ = 0;  // of the newest event
  std::vector<Open> stack_;
  std::map<YAML::anchor_t, Anchored> anchors_;
  YAML::Node root_{YAML::NodeType::Null};
  bool done_ = false;
};

/// Looks at what follows the first document without building it: where the next one starts
/// (its first event's mark), then stops.
class Probe final : public YAML::EventHandler {
 public:
  struct Seen {
    YAML::Mark start, first;
  };
  void OnDocumentStart(const YAML::Mark& m) override { start_ = m; }
  void OnDocumentEnd() override { throw Seen{start_, start_}; }
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { throw Seen{start_, m}; }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { throw Seen{start_, m}; }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    throw Seen{start_, m};
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    throw Seen{start_, m};
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    throw Seen{start_, m};
  }
  void OnMapEnd() override {}

 private:
  YAML::Mark start_;
};

/// Whether a second document starting at byte `pos` is one a writer meant: it begins with "---",
/// or a "..." line ends the first.
bool markedDocument(std::string_view text, std::size_t first_end, std::size_t pos) {
  if (text.substr(pos, 3) == "---") return true;
  std::size_t i = first_end;
  while (i < pos) {
    const std::size_t nl = text.find('\n', i);
    const std::size_t line_end = nl == std::string_view::npos ? text.size() : nl;
    std::string_view line = text.substr(i, line_end - i);
    while (!line.empty() && (line.back() == ' ' || line.back() == '\t' || line.back() == '\r'))
      line.remove_suffix(1);
    if (line == "...") return true;
    if (nl == std::string_view::npos) break;
    i = nl + 1;
  }
  return false;
}

}  // namespace

void setYamlStopCheck(YamlStopCheck check) noexcept {
  g_stop.store(check, std::memory_order_relaxed);
}

bool yamlStopRequested() noexcept { return stopRequested(); }

std::optional<YAML::Node> loadYamlText(const std::string& text, const std::string& file,
                                       int max_nesting, ConfigError& err) {
  YamlLimits lim;
  lim.max_nesting = max_nesting;
  return loadYamlText(text, file, lim, err);
}

std::optional<YAML::Node> loadYamlText(const std::string& text, const std::string& file,
                                       const YamlLimits& lim, ConfigError& err) {
  err = ConfigError{};
  err.file = file;
  if (text.find('\0') != std::string::npos) {
    err.message = "found a NUL byte; allowed a YAML text file";
    return std::nullopt;
  }
  const int depth = cfg::nestingDepth(text);
  if (depth > lim.max_nesting) {
    err.message = "found collections nested " + std::to_string(depth) + " deep; allowed at most " +
                  std::to_string(lim.max_nesting);
    return std::nullopt;
  }
  const std::size_t max_nodes = lim.max_nodes > 0 ? lim.max_nodes : 2 * text.size() + 64;
  StopCheckingBuf buf(text);
  std::istream in(&buf);
  try {
    YAML::Parser parser(in);
    Builder b(lim, max_nodes);
    if (!parser.HandleNextDocument(b)) {
      if (stopRequested()) throw Abort{0, "interrupted by a stop signal while reading the YAML"};
      return YAML::Node(YAML::NodeType::Null);  // no document: empty, or only comments
    }
    if (!b.done())
      throw Abort{0, std::string("found a YAML document that did not end; allowed ") + lim.allowed};
    // A second document? Only its start is read: LoadAll's loop is never entered.
    Probe probe;
    try {
      if (parser.HandleNextDocument(probe)) throw Probe::Seen{};
    } catch (const Probe::Seen& s) {
      const std::size_t start = s.start.pos < 0 ? 0 : static_cast<std::size_t>(s.start.pos);
      const bool progress = start > b.furthest();
      if (progress && markedDocument(text, b.furthest(), start)) {
        err.line = s.first.line + 1;
        err.message = "found 2 YAML documents (separated by '---'); allowed one";
      } else {
        // The parser stopped at input it could not consume (yaml-cpp 0.7 then reports a null
        // document where it stopped, again and again).
        const int line = s.start.line + 1;
        const std::size_t at = std::min(start, text.size());
        std::string what = text.substr(at, std::min<std::size_t>(20, text.size() - at));
        what = what.substr(0, what.find('\n'));
        err.line = line;
        err.message = "found malformed YAML (the parser stopped at line " + std::to_string(line) +
                      ", column " + std::to_string(s.start.column + 1) +
                      (what.empty() ? std::string() : ": '" + cfg::shorten(what) + "'") +
                      ", before the end of the text); allowed " + lim.allowed;
      }
      return std::nullopt;
    }
    if (stopRequested()) throw Abort{0, "interrupted by a stop signal while reading the YAML"};
    return b.root();
  } catch (const Abort& a) {
    err.line = a.line;
    err.message = a.message;
  } catch (const YAML::Exception& e) {
    err.line = e.mark.is_null() ? 0 : e.mark.line + 1;
    err.message = "found malformed YAML (" + e.msg + "); allowed " + lim.allowed;
  }
  return std::nullopt;
}

namespace cfg {

int lineOf(const YAML::Node& n, int fallback) {
  if (!n.IsDefined()) return fallback;
  const std::string& tag = n.Tag();
  if (tag.size() < 3 || tag[0] != '!' || tag[1] != '@') return fallback;
  int line = 0;
  const auto r = std::from_chars(tag.data() + 2, tag.data() + tag.size(), line);
  return r.ec == std::errc() && r.ptr == tag.data() + tag.size() && line > 0 ? line : fallback;
}

}  // namespace cfg

}  // namespace forcelab::app
