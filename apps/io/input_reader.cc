#include "apps/io/input_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <algorithm>
#include <sstream>
#include <unordered_map>

namespace quadsim {

namespace fs = std::filesystem;

namespace {

void SetYamlPath(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
                 const YAML::Node& value) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  YAML::Node child = node[parts[i]];
  if (!child.IsDefined() || !child.IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  SetYamlPath(node[parts[i]], parts, i + 1, value);
}

// The text of a map key for messages: the scalar, or the key node in YAML flow style.
std::string KeyText(const YAML::Node& key) {
  if (key.IsScalar()) return key.Scalar();
  return YamlFlow(key);
}

using FailFn =
    std::function<void(const std::string&, const YAML::Node&, const std::string&)>;

// Every map key under a node must be a plain (scalar) name and appear once per map. A key that
// is not a plain name (`~:`, `[a]:`, `{a: 1}:`, an empty flow entry) is refused here, before
// anything looks keys up: yaml-cpp's lookup by name never matches such a key.
//
// An alias (`*a`) is the very node of its anchor (`&a`), so a document is a graph: ten anchors
// of nine aliases each are 478 bytes and 9^10 nodes once expanded. Each distinct node is
// therefore visited once (its keys checked at the first path that reaches it) and its size as
// expanded is memoised; a value whose expanded size passes kMaxExpandedNodes, or an alias inside
// its own anchor (a cycle), is refused, so that whatever reads the tree afterwards (the readers,
// the metrics echo, a study's `--set` texts) walks a bounded number of nodes.
// fail(key, node, what) reports.
class KeyChecker {
 public:
  explicit KeyChecker(FailFn fail) : fail_(std::move(fail)) {}

  // The node count of `node` with every alias expanded (at most kMaxExpandedNodes).
  std::size_t Visit(const YAML::Node& node, const std::string& key) {
    // yaml-cpp has no public node identity, but Scalar() returns a reference into the node's
    // data, which an alias shares with its anchor (and any copy of a Node handle shares too).
    const void* id = &node.Scalar();
    const auto [it, fresh] = size_.emplace(id, kInProgress);
    if (!fresh) {
      if (it->second == kInProgress) {
        fail_(key, node, "an alias refers to a node it is part of (an endless value)");
      }
      return it->second;
    }
    std::size_t size = 1;
    auto add = [&](const YAML::Node& child, const std::string& child_key) {
      size += Visit(child, child_key);
      if (size > kMaxExpandedNodes) {
        fail_(key, node,
              "aliases (*name) expand this value to more than " +
                  std::to_string(kMaxExpandedNodes) +
                  " nodes, the limit (each alias counts as a copy of what its anchor names; "
                  "a file of at most 1 MB without aliases has fewer)");
      }
    };
    auto join = [&](const std::string& k) { return key.empty() ? k : key + "." + k; };
    if (node.IsMap()) {
      std::map<std::string, int> seen;  // key -> line (1-based)
      for (auto i = node.begin(); i != node.end(); ++i) {
        const YAML::Node k = i->first;
        if (!k.IsScalar()) {
          fail_(join(KeyText(k)), k,
                "keys must be plain names, got " +
                    (k.IsNull() ? std::string("an empty key (~)") : KeyText(k)));
        }
        const std::string name = k.Scalar();
        const auto [pos, first] = seen.emplace(name, k.Mark().line + 1);
        if (!first) {
          fail_(join(name), k,
                "duplicate key (first at line " + std::to_string(pos->second) + ")");
        }
        add(k, join(name));
        add(i->second, join(name));
      }
    } else if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) {
        add(node[i], key + "[" + std::to_string(i) + "]");
      }
    }
    size_[id] = size;
    return size;
  }

 private:
  static constexpr std::size_t kInProgress = ~std::size_t{0};
  FailFn fail_;
  std::unordered_map<const void*, std::size_t> size_;
};

void CheckKeys(const YAML::Node& node, const std::string& prefix, const FailFn& fail) {
  KeyChecker(fail).Visit(node, prefix);
}

// What to do about a YAML syntax error at 0-based `line` of `text`: a tab is named as a tab
// (YAML indents with spaces only); a map or list that does not end is an indentation problem.
std::string SyntaxHint(const std::string& text, int line, const std::string& msg) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  // a tab in the indentation of the error line or the line before it
  for (int l = std::max(0, line - 1); l <= line && l < static_cast<int>(lines.size()); ++l) {
    const std::string& t = lines[l];
    const std::size_t first = t.find_first_not_of(" \t");
    const std::size_t tab = t.find('\t');
    if (tab != std::string::npos && (first == std::string::npos || tab < first)) {
      return " (line " + std::to_string(l + 1) + " is indented with a tab character, column " +
             std::to_string(tab + 1) + ": YAML indents with spaces only)";
    }
  }
  // yaml-cpp's texts (yaml-cpp/exceptions.h): "end of map flow not found", "end of sequence
  // flow not found" for an unclosed { or [; "end of map not found", "end of sequence not
  // found", "illegal map value", "illegal block entry" for a block whose indentation is off
  if (msg.find("flow not found") != std::string::npos) {
    return " (a '{' or '[' opened on this line or before it is not closed)";
  }
  if (msg.find("end of map not found") != std::string::npos ||
      msg.find("end of sequence not found") != std::string::npos ||
      msg.find("illegal map value") != std::string::npos ||
      msg.find("illegal block entry") != std::string::npos) {
    return " (check the indentation of line " + std::to_string(line + 1) +
           " against the lines above it: the keys of one map start in the same column, a "
           "nested map is indented further, and 'key: value' needs a space after the colon)";
  }
  return "";
}

}  // namespace

std::string ReadInputFile(const std::string& path, const std::string& what,
                          std::size_t max_bytes) {
  auto fail = [&](const std::string& problem) -> std::string {
    throw InputError(path + ":0: key '(file)': " + problem);
  };
  // A NUL byte (from Python) would silently cut the path short: another file.
  if (path.find('\0') != std::string::npos) fail("the path contains a NUL byte");
  // O_NONBLOCK: opening a named pipe must not wait for a writer; fstat then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int err = errno;
    std::error_code ec;
    fail("cannot read the " + what + ": " + std::strerror(err) + " (looked for " +
         fs::absolute(path, ec).lexically_normal().string() + ")");
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    fail("not a regular file (the " + what + " must be a file)");
  }
  const std::string limit = std::to_string(max_bytes / (1024 * 1024)) + " MB";
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    ::close(fd);
    fail("larger than the limit of " + limit + " (" + std::to_string(max_bytes) +
         " bytes) for a " + what + ": " + std::to_string(st.st_size) + " bytes");
  }
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      ::close(fd);
      fail("cannot read the " + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {
      ::close(fd);
      fail("larger than the limit of " + limit + " (" + std::to_string(max_bytes) +
           " bytes) for a " + what);
    }
  }
  ::close(fd);
  return text;
}

InputReader::InputReader(std::shared_ptr<const std::string> file,
                         std::shared_ptr<const std::string> dir, YAML::Node node,
                         std::string prefix,
                         std::shared_ptr<const std::map<std::string, std::string>> overrides,
                         std::shared_ptr<const std::string> set_dir,
                         std::shared_ptr<Levels> levels)
    : file_(std::move(file)),
      dir_(std::move(dir)),
      set_dir_(std::move(set_dir)),
      levels_(std::move(levels)),
      node_(std::move(node)),
      prefix_(std::move(prefix)),
      overrides_(std::move(overrides)) {}

InputReader InputReader::Parse(const std::string& text, const std::string& file,
                               const std::string& dir, const std::vector<std::string>& overrides,
                               const std::string& set_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ": key '(syntax)': " +
                     e.msg + SyntaxHint(text, e.mark.line, e.msg));
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(file + ":1: key '(top level)': expected a map of keys");
  const std::map<std::string, std::string> no_overrides;
  CheckKeys(root, "", [&](const std::string& k, const YAML::Node& n, const std::string& what) {
    ThrowInputError(file, no_overrides, k, n, root, what);
  });
  auto set_map = std::make_shared<std::map<std::string, std::string>>();
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError(file + ": --set " + o + ": key '" + o + "': expected key=value (e.g. video.fps=30)");
    }
    const std::string key = o.substr(0, eq);
    std::vector<std::string> parts;
    std::stringstream ss(key);
    std::string part;
    while (std::getline(ss, part, '.')) {
      if (part.empty()) {
        throw InputError(file + ": --set " + o + ": key '" + key + "': empty path element");
      }
      parts.push_back(part);
    }
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw InputError(file + ": --set " + o + ": key '" + key + "': " + e.msg);
    }
    CheckKeys(value, key, [&](const std::string& k, const YAML::Node&, const std::string& what) {
      throw InputError(file + ": --set " + o + ": key '" + k + "': " + what);
    });
    SetYamlPath(root, parts, 0, value);
    (*set_map)[key] = o;
  }
  return InputReader(std::make_shared<const std::string>(file),
                     std::make_shared<const std::string>(dir), root, "", set_map,
                     std::make_shared<const std::string>(set_dir), std::make_shared<Levels>());
}

InputReader InputReader::Load(const std::string& path, const std::vector<std::string>& overrides,
                              const std::string& what, const std::string& set_dir) {
  const std::string text = ReadInputFile(path, what);
  const std::string dir = fs::path(path).parent_path().empty()
                              ? std::string(".")
                              : fs::path(path).parent_path().string();
  return Parse(text, path, dir, overrides, set_dir);
}

const std::string* InputReader::SetBy(const std::string& key) const {
  for (const auto& [path, text] : *overrides_) {
    if (key == path || key.rfind(path + ".", 0) == 0) return &text;
  }
  return nullptr;
}

std::string InputReader::Key(const std::string& k) const {
  return prefix_.empty() ? k : prefix_ + "." + k;
}

YAML::Node InputReader::Get(const std::string& k) {
  known_.insert(k);
  (*levels_)[prefix_].insert(k);
  // The const lookup: the non-const operator[] of yaml-cpp adds the key when it is missing.
  const YAML::Node& map = node_;
  YAML::Node child = map[k];
  if (child.IsDefined() && child.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return child;
}

bool InputReader::Has(const std::string& k) { return Get(k).IsDefined(); }

void InputReader::Fail(const std::string& k, const YAML::Node& n, const std::string& what) const {
  ThrowInputError(*file_, *overrides_, Key(k), n, node_, what);
}

std::string InputReader::Where(const std::string& k, const YAML::Node& n) const {
  try {
    Fail(k, n, "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string InputReader::Describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a map";
  return "nothing";
}

double InputReader::ToNumber(const std::string& k, const YAML::Node& n) const {
  double v = 0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
    Fail(k, n, "expected a number, got " + Describe(n));
  }
  if (!std::isfinite(v)) Fail(k, n, "must be finite");
  return v;
}

std::vector<double> InputReader::ToNumbers(const std::string& k, const YAML::Node& n) const {
  std::vector<double> out;
  if (n.IsScalar()) {
    out.push_back(ToNumber(k, n));
    return out;
  }
  if (!n.IsSequence() || n.size() == 0) Fail(k, n, "expected a list of numbers, got " + Describe(n));
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(ToNumber(k, n[i]));
  return out;
}

std::string InputReader::ToScalar(const std::string& k, const YAML::Node& n) const {
  if (!n.IsScalar()) Fail(k, n, "expected a single value, got " + Describe(n));
  return n.Scalar();
}

double InputReader::Number(const std::string& k, double def, double lo, double hi,
                          bool lo_open) {
  YAML::Node n = Get(k);
  if (!n.IsDefined()) return def;
  const double v = ToNumber(k, n);
  CheckRange(k, n, v, lo, hi, lo_open);
  return v;
}

std::optional<double> InputReader::OptionalNumber(const std::string& k, double lo, double hi,
                                                  bool lo_open) {
  YAML::Node n = Get(k);
  if (!n.IsDefined()) return std::nullopt;
  const double v = ToNumber(k, n);
  CheckRange(k, n, v, lo, hi, lo_open);
  return v;
}

void InputReader::CheckRange(const std::string& k, const YAML::Node& n, double v, double lo,
                             double hi, bool lo_open) const {
  if ((lo_open ? v <= lo : v < lo) || v > hi) {
    std::ostringstream os;
    os << "must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << "], got " << v;
    Fail(k, n, os.str());
  }
}

Eigen::VectorXd InputReader::Vector(const std::string& k, const Eigen::VectorXd& def) {
  YAML::Node n = Get(k);
  if (!n.IsDefined()) return def;
  return ToVector(k, n, static_cast<int>(def.size()));
}

Eigen::Vector3d InputReader::Vec3(const std::string& k, const Eigen::Vector3d& def) {
  return Vector(k, def);
}

Eigen::VectorXd InputReader::ToVector(const std::string& k, const YAML::Node& n, int size) const {
  if (!n.IsSequence() || static_cast<int>(n.size()) != size) {
    Fail(k, n, "expected a list of " + std::to_string(size) + " numbers, got " + Describe(n));
  }
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) {
    double x = 0;
    if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], x) || !std::isfinite(x)) {
      Fail(k, n, "element " + std::to_string(i) + " is not a finite number");
    }
    v[i] = x;
  }
  return v;
}

long long InputReader::Integer(const std::string& k, long long def, long long lo, long long hi) {
  YAML::Node n = Get(k);
  if (!n.IsDefined()) return def;
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
    Fail(k, n, "expected an integer, got " + Describe(n));
  }
  if (v < lo || v > hi) {
    Fail(k, n, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                   std::to_string(v));
  }
  return v;
}

bool InputReader::Bool(const std::string& k, bool def) {
  YAML::Node n = Get(k);
  if (!n.IsDefined()) return def;
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    Fail(k, n, "expected true or false, got " + Describe(n));
  }
  return v;
}

std::string InputReader::String(const std::string& k, const std::string& def) {
  YAML::Node n = Get(k);
  if (!n.IsDefined()) return def;
  return ToScalar(k, n);
}

std::string InputReader::Choice(const std::string& k, const std::string& def,
                                const std::vector<std::string>& choices) {
  YAML::Node n = Get(k);
  const std::string v = String(k, def);
  for (const auto& c : choices) {
    if (v == c) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  Fail(k, n, "'" + v + "' is not one of: " + list);
}

std::string InputReader::Resolve(const std::string& p) const {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(*dir_) / p).lexically_normal().string();
}

std::string InputReader::ExistingFile(const std::string& k, const std::string& def) {
  YAML::Node n = Get(k);
  if (!n.IsDefined()) return def;
  const std::string raw = ToScalar(k, n);
  if (raw.empty()) Fail(k, n, "empty path");
  if (raw.find('\0') != std::string::npos) Fail(k, n, "the path contains a NUL byte");
  // A path typed on the command line (--set) is the user's: relative to where they typed it.
  const bool typed = SetBy(Key(k)) != nullptr;
  std::string p = raw;
  if (!typed) {
    p = Resolve(raw);
  } else if (!set_dir_->empty() && !fs::path(raw).is_absolute()) {
    p = (fs::path(*set_dir_) / raw).lexically_normal().string();
  }
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    std::string where;
    if (!fs::path(raw).is_absolute()) {
      where = typed ? (set_dir_->empty() ? " (a --set path is relative to the working folder, "
                                         : " (a --set path here is relative to ")
                    : " (relative to the folder of " + *file_ + ", ";
      if (typed && !set_dir_->empty()) where += *set_dir_ + ", ";
      where += "looked for " + fs::absolute(p, ec).lexically_normal().string() + ")";
    }
    Fail(k, n, "file not found: " + p + where);
  }
  if (!fs::is_regular_file(p, ec)) Fail(k, n, "not a regular file: " + p);
  return p;
}

InputReader InputReader::Child(const std::string& k) {
  YAML::Node n = Get(k);
  if (!n.IsMap()) Fail(k, n, "expected a map of keys, got " + Describe(n));
  return InputReader(file_, dir_, n, Key(k), overrides_, set_dir_, levels_);
}

InputReader InputReader::Sub(const YAML::Node& node, const std::string& key) const {
  if (!node.IsMap()) Fail(key, node, "expected a map of keys, got " + Describe(node));
  return InputReader(file_, dir_, node, Key(key), overrides_, set_dir_, levels_);
}

void InputReader::Finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (known_.count(k) == 0) {
      std::string list;
      for (const auto& c : known_) list += (list.empty() ? "" : ", ") + c;
      Fail(k, it->first, "unknown key" + Suggestion(k) + " (known here: " + list + ")");
    }
  }
}

namespace {

// Levenshtein distance of two short names (keys), for "did you mean".
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string InputReader::Suggestion(const std::string& k) const {
  // A known key of another level of the file: where it belongs.
  std::vector<std::string> elsewhere;
  for (const auto& [level, keys] : *levels_) {
    if (level != prefix_ && keys.count(k) > 0) elsewhere.push_back(level);
  }
  if (!elsewhere.empty()) {
    std::string at;
    for (const std::string& level : elsewhere) {
      at += (at.empty() ? "" : " or ") +
            (level.empty() ? std::string("the top level") : "'" + level + "' (" + level + "." + k + ")");
    }
    return ": '" + k + "' is a key of " + at + ", not of " +
           (prefix_.empty() ? std::string("the top level") : "'" + prefix_ + "'");
  }
  // The nearest known key of this level, when close (a typo): at most a third of its letters.
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const std::string& c : known_) {
    const std::size_t d = EditDistance(k, c);
    if (d < best_d) best_d = d, best = c;
  }
  if (!best.empty() && best_d <= std::max<std::size_t>(1, best.size() / 3)) {
    return ": did you mean '" + best + "'?";
  }
  return "";
}

std::vector<std::string> InputReader::Keys() const {
  std::vector<std::string> keys;
  for (auto it = node_.begin(); it != node_.end(); ++it) keys.push_back(it->first.Scalar());
  return keys;
}

namespace {

Gains ReadGains(InputReader r, ControlLaw fallback);

}  // namespace

Gains LoadGains(const std::string& path, ControlLaw fallback) {
  return ReadGains(InputReader::Load(path, {}, "gains file"), fallback);
}

Gains ParseGains(const std::string& text, const std::string& file, ControlLaw fallback) {
  return ReadGains(InputReader::Parse(text, file, ".", {}), fallback);
}

namespace {

Gains ReadGains(InputReader r, ControlLaw fallback) {
  const YAML::Node& map = r.node();
  std::map<std::string, std::string> kv;
  for (const std::string& k : r.Keys()) {
    const YAML::Node v = map[k];
    if (!v.IsScalar()) {
      r.Fail(k, v, v.IsNull() ? "has no value" : "expected a single value, got " + InputReader::Describe(v));
    }
    kv[k] = v.Scalar();
  }
  ControlLaw law = fallback;
  const auto it = kv.find("controller");
  if (it != kv.end() && !ParseControlLaw(it->second, &law)) {
    r.Fail("controller", map["controller"],
           "unknown controller '" + it->second + "' (bsmc, smc, bsc)");
  }
  Gains g(law);
  if (g.Apply(kv).empty()) return g;
  // Name the key that fails: the keys one by one, in the order Apply takes them.
  Gains probe(law);
  for (const auto& [k, v] : kv) {
    const std::string error = probe.Apply({{k, v}});
    if (!error.empty()) r.Fail(k, map[k], error);
  }
  r.Fail("(file)", map, g.Apply(kv));
}

}  // namespace

std::string YamlFlow(const YAML::Node& n) {
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

}  // namespace quadsim
