#include "apps/io/input_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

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

}  // namespace

InputReader::InputReader(std::shared_ptr<const std::string> file,
                         std::shared_ptr<const std::string> dir, YAML::Node node,
                         std::string prefix,
                         std::shared_ptr<const std::map<std::string, std::string>> overrides)
    : file_(std::move(file)),
      dir_(std::move(dir)),
      node_(std::move(node)),
      prefix_(std::move(prefix)),
      overrides_(std::move(overrides)) {}

InputReader InputReader::Parse(const std::string& text, const std::string& file,
                               const std::string& dir,
                               const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ": key '(syntax)': " +
                        e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(file + ":1: key '(top level)': expected a map of keys");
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
    SetYamlPath(root, parts, 0, value);
    (*set_map)[key] = o;
  }
  return InputReader(std::make_shared<const std::string>(file),
                     std::make_shared<const std::string>(dir), root, "", set_map);
}

InputReader InputReader::Load(const std::string& path, const std::vector<std::string>& overrides,
                              const std::string& what) {
  std::ifstream in(path);
  std::error_code ec;
  if (!in || !fs::is_regular_file(path, ec)) {
    throw InputError(path + ":0: key '(file)': cannot read the " + what);
  }
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string dir = fs::path(path).parent_path().empty()
                              ? std::string(".")
                              : fs::path(path).parent_path().string();
  return Parse(buf.str(), path, dir, overrides);
}

std::string InputReader::Key(const std::string& k) const {
  return prefix_.empty() ? k : prefix_ + "." + k;
}

YAML::Node InputReader::Get(const std::string& k) {
  known_.insert(k);
  YAML::Node child = node_[k];
  if (child.IsDefined() && child.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  return child;
}

bool InputReader::Has(const std::string& k) { return Get(k).IsDefined(); }

void InputReader::Fail(const std::string& k, const YAML::Node& n, const std::string& what) const {
  ThrowInputError(*file_, *overrides_, Key(k), n, node_, what);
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
  const std::string p = Resolve(raw);
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) Fail(k, n, "file not found: " + p);
  return p;
}

InputReader InputReader::Child(const std::string& k) {
  YAML::Node n = Get(k);
  if (!n.IsMap()) Fail(k, n, "expected a map of keys, got " + Describe(n));
  return InputReader(file_, dir_, n, Key(k), overrides_);
}

InputReader InputReader::Sub(const YAML::Node& node, const std::string& key) const {
  if (!node.IsMap()) Fail(key, node, "expected a map of keys, got " + Describe(node));
  return InputReader(file_, dir_, node, Key(key), overrides_);
}

void InputReader::Finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (known_.count(k) == 0) {
      std::string list;
      for (const auto& c : known_) list += (list.empty() ? "" : ", ") + c;
      Fail(k, it->first, "unknown key (known here: " + list + ")");
    }
  }
}

std::string YamlFlow(const YAML::Node& n) {
  YAML::Emitter out;
  out << YAML::Flow << n;
  return out.c_str();
}

}  // namespace quadsim
