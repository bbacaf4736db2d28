#include "controller/control/gains.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace quadsim {
namespace {

// name order inside a family
constexpr const char* kSlotSuffix[6] = {"phi", "theta", "psi", "x", "y", "z"};
constexpr const char* kChannelSuffix[6] = {"x", "y", "z", "phi", "theta", "psi"};

const std::vector<std::string>& FamiliesOf(ControlLaw law) {
  static const std::vector<std::string> kBsmc = {"c", "k", "h", "mu"};
  static const std::vector<std::string> kSmc = {"lambda", "k"};
  static const std::vector<std::string> kBsc = {"c1", "c2"};
  switch (law) {
    case ControlLaw::kSmc:
      return kSmc;
    case ControlLaw::kBsc:
      return kBsc;
    case ControlLaw::kBsmc:
    default:
      return kBsmc;
  }
}

int ChannelFromSuffix(const std::string& s) {
  for (int i = 0; i < 6; ++i) {
    if (s == kChannelSuffix[i]) return i;
  }
  return -1;
}

bool ParseDouble(const std::string& text, double* v) {
  if (text.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  while (end != nullptr && (*end == ' ' || *end == '\t')) ++end;
  return end != nullptr && *end == '\0';
}

std::string FormatDouble(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace

const char* ChannelSuffix(int channel) {
  return channel >= 0 && channel < 6 ? kChannelSuffix[channel] : "?";
}

const char* ToString(SwitchingType type) {
  switch (type) {
    case SwitchingType::kSat:
      return "sat";
    case SwitchingType::kTanh:
      return "tanh";
    case SwitchingType::kSign:
    default:
      return "sign";
  }
}

bool ParseSwitchingType(const std::string& text, SwitchingType* type) {
  if (text == "sign") {
    *type = SwitchingType::kSign;
  } else if (text == "sat") {
    *type = SwitchingType::kSat;
  } else if (text == "tanh") {
    *type = SwitchingType::kTanh;
  } else {
    return false;
  }
  return true;
}

bool Switching::OutsideLayer(double s) const {
  if (type == SwitchingType::kSign) return s != 0.0;
  return std::abs(s) >= boundary;
}

const char* ToString(ControlLaw law) {
  switch (law) {
    case ControlLaw::kSmc:
      return "smc";
    case ControlLaw::kBsc:
      return "bsc";
    case ControlLaw::kBsmc:
    default:
      return "bsmc";
  }
}

bool ParseControlLaw(const std::string& text, ControlLaw* law) {
  if (text == "bsmc") {
    *law = ControlLaw::kBsmc;
  } else if (text == "smc") {
    *law = ControlLaw::kSmc;
  } else if (text == "bsc") {
    *law = ControlLaw::kBsc;
  } else {
    return false;
  }
  return true;
}

Gains::Gains(ControlLaw law, Raw) : law_(law), values_(FamiliesOf(law).size() * 6, 0.0) {}

Gains::Gains(ControlLaw law) : Gains(Default(law)) {}

Gains Gains::BsmcThesis() {
  Gains g(ControlLaw::kBsmc, Raw{});
  // Table 5-2, slot order phi, theta, psi, x, y, z
  const double c[6] = {4.6534, 90.3252, 46.0854, 2.5487, 1.7297, 0.6906};
  const double k[6] = {80.9636, 87.8250, 3.7395, 14.7240, 0.1348, 62.2074};
  const double h[6] = {52.8354, 86.9526, 9.6185, 2.0858, 0.0, 0.7383};
  const double mu[6] = {87.0379, 31.0951, 86.7513, 0.0, 3.2361, 65.7034};
  for (int s = 0; s < 6; ++s) {
    g.values_[0 * 6 + s] = c[s];
    g.values_[1 * 6 + s] = k[s];
    g.values_[2 * 6 + s] = h[s];
    g.values_[3 * 6 + s] = mu[s];
  }
  // docs/reproduction.md: sat(delta/0.1) in x, y, z; sign in phi, theta, psi
  for (int ch = kChX; ch <= kChZ; ++ch) g.switching[ch] = {SwitchingType::kSat, 0.1};
  for (int ch = kChPhi; ch <= kChPsi; ++ch) g.switching[ch] = {SwitchingType::kSign, 0.1};
  return g;
}

Gains Gains::SmcDefault() {
  Gains g(ControlLaw::kSmc, Raw{});
  // slot order phi, theta, psi, x, y, z
  const double lambda[6] = {20.0, 20.0, 10.0, 1.5, 1.5, 2.0};
  const double k[6] = {40.0, 40.0, 20.0, 1.5, 1.5, 4.0};
  for (int s = 0; s < 6; ++s) {
    g.values_[0 * 6 + s] = lambda[s];
    g.values_[1 * 6 + s] = k[s];
  }
  // sign everywhere would run away in fixed-step position loops (docs/control.md); a thin layer there
  for (int ch = kChX; ch <= kChZ; ++ch) g.switching[ch] = {SwitchingType::kSat, 0.1};
  for (int ch = kChPhi; ch <= kChPsi; ++ch) g.switching[ch] = {SwitchingType::kSign, 0.1};
  return g;
}

Gains Gains::BscDefault() {
  Gains g(ControlLaw::kBsc, Raw{});
  const double c1[6] = {20.0, 20.0, 10.0, 1.5, 1.5, 2.0};
  const double c2[6] = {20.0, 20.0, 10.0, 2.0, 2.0, 3.0};
  for (int s = 0; s < 6; ++s) {
    g.values_[0 * 6 + s] = c1[s];
    g.values_[1 * 6 + s] = c2[s];
  }
  for (int ch = 0; ch < 6; ++ch) g.switching[ch] = {SwitchingType::kSign, 0.1};  // unused
  return g;
}

Gains Gains::Default(ControlLaw law) {
  switch (law) {
    case ControlLaw::kSmc:
      return SmcDefault();
    case ControlLaw::kBsc:
      return BscDefault();
    case ControlLaw::kBsmc:
    default:
      return BsmcThesis();
  }
}

const std::vector<std::string>& Gains::Families() const { return FamiliesOf(law_); }

std::vector<std::string> Gains::Names() const {
  std::vector<std::string> names;
  for (const std::string& f : Families()) {
    for (int s = 0; s < 6; ++s) names.push_back(f + "_" + kSlotSuffix[s]);
  }
  return names;
}

bool Gains::SetByName(const std::string& name, double value) {
  if (!std::isfinite(value) || value < 0.0) return false;
  const size_t us = name.rfind('_');
  if (name == "filter_wn") {
    if (!(value > 0.0)) return false;
    options.filter_wn = value;
    return true;
  }
  if (name == "filter_zeta") {
    if (!(value > 0.0)) return false;
    options.filter_zeta = value;
    return true;
  }
  if (us == std::string::npos) return false;
  const std::string family = name.substr(0, us);
  const int ch = ChannelFromSuffix(name.substr(us + 1));
  if (ch < 0) return false;
  if (family == "boundary") {
    if (!(value > 0.0)) return false;
    switching[ch].boundary = value;
    return true;
  }
  const std::vector<std::string>& fams = Families();
  for (size_t f = 0; f < fams.size(); ++f) {
    if (fams[f] == family) {
      Set(static_cast<int>(f), ch, value);
      return true;
    }
  }
  return false;
}

bool Gains::GetByName(const std::string& name, double* value) const {
  if (name == "filter_wn") {
    *value = options.filter_wn;
    return true;
  }
  if (name == "filter_zeta") {
    *value = options.filter_zeta;
    return true;
  }
  const size_t us = name.rfind('_');
  if (us == std::string::npos) return false;
  const std::string family = name.substr(0, us);
  const int ch = ChannelFromSuffix(name.substr(us + 1));
  if (ch < 0) return false;
  if (family == "boundary") {
    *value = switching[ch].boundary;
    return true;
  }
  const std::vector<std::string>& fams = Families();
  for (size_t f = 0; f < fams.size(); ++f) {
    if (fams[f] == family) {
      *value = Get(static_cast<int>(f), ch);
      return true;
    }
  }
  return false;
}

Eigen::VectorXd Gains::ToVector() const {
  return Eigen::Map<const Eigen::VectorXd>(values_.data(), values_.size());
}

void Gains::FromVector(const Eigen::VectorXd& v) {
  for (int i = 0; i < size() && i < v.size(); ++i) values_[i] = v[i];
}

std::string Gains::Apply(const std::map<std::string, std::string>& params) {
  for (const auto& [key, raw] : params) {
    const std::string value = Trim(raw);
    if (key == "controller" || key == "law") {
      ControlLaw l;
      if (!ParseControlLaw(value, &l)) {
        return "gain '" + key + "': unknown controller '" + value + "' (bsmc, smc, bsc)";
      }
      if (l != law_) {
        return std::string("gain '") + key + "': file is for '" + value + "', controller is '" +
               ToString(law_) + "'";
      }
      continue;
    }
    if (key.rfind("switch_", 0) == 0) {
      const int ch = ChannelFromSuffix(key.substr(7));
      if (ch < 0) return "unknown gain key '" + key + "'";
      if (!ParseSwitchingType(value, &switching[ch].type)) {
        return "gain '" + key + "': unknown switching function '" + value +
               "' (sign, sat, tanh)";
      }
      continue;
    }
    if (key == "differentiator") {
      if (value == "backward") {
        options.differentiator = DifferentiatorType::kBackward;
      } else if (value == "filter") {
        options.differentiator = DifferentiatorType::kFilter;
      } else {
        return "gain 'differentiator': unknown value '" + value + "' (backward, filter)";
      }
      continue;
    }
    if (key == "psi_source") {
      if (value == "reference") {
        options.psi_from_reference = true;
      } else if (value == "measured") {
        options.psi_from_reference = false;
      } else {
        return "gain 'psi_source': unknown value '" + value + "' (reference, measured)";
      }
      continue;
    }
    if (key == "negative_thrust") {
      if (value == "divide") {
        options.divide_negative_thrust = true;
      } else if (value == "level") {
        options.divide_negative_thrust = false;
      } else {
        return "gain 'negative_thrust': unknown value '" + value + "' (divide, level)";
      }
      continue;
    }
    double v = 0.0;
    if (!GetByName(key, &v)) return "unknown gain key '" + key + "'";
    if (!ParseDouble(value, &v)) return "gain '" + key + "': not a number ('" + value + "')";
    if (!SetByName(key, v)) {
      return "gain '" + key + "': must be finite and " +
             std::string(key.rfind("boundary_", 0) == 0 || key.rfind("filter_", 0) == 0
                             ? "> 0"
                             : ">= 0") +
             " (got " + value + ")";
    }
  }
  return "";
}

std::map<std::string, std::string> Gains::ToParamMap() const {
  std::map<std::string, std::string> m;
  m["controller"] = ToString(law_);
  const std::vector<std::string> names = Names();
  for (size_t i = 0; i < names.size(); ++i) m[names[i]] = FormatDouble(values_[i]);
  for (int ch = 0; ch < 6; ++ch) {
    m[std::string("switch_") + kChannelSuffix[ch]] = ToString(switching[ch].type);
    m[std::string("boundary_") + kChannelSuffix[ch]] = FormatDouble(switching[ch].boundary);
  }
  m["differentiator"] =
      options.differentiator == DifferentiatorType::kFilter ? "filter" : "backward";
  m["filter_wn"] = FormatDouble(options.filter_wn);
  m["filter_zeta"] = FormatDouble(options.filter_zeta);
  m["psi_source"] = options.psi_from_reference ? "reference" : "measured";
  m["negative_thrust"] = options.divide_negative_thrust ? "divide" : "level";
  return m;
}

std::string Gains::Validate() const {
  const std::vector<std::string> names = Names();
  for (size_t i = 0; i < values_.size(); ++i) {
    if (!std::isfinite(values_[i]) || values_[i] < 0.0) {
      return "gain '" + names[i] + "' must be finite and >= 0 (got " + FormatDouble(values_[i]) +
             ")";
    }
  }
  for (int ch = 0; ch < 6; ++ch) {
    if (!(switching[ch].boundary > 0.0) || !std::isfinite(switching[ch].boundary)) {
      return std::string("gain 'boundary_") + kChannelSuffix[ch] + "' must be > 0";
    }
  }
  if (!(options.filter_wn > 0.0)) return "gain 'filter_wn' must be > 0";
  if (!(options.filter_zeta > 0.0)) return "gain 'filter_zeta' must be > 0";
  return "";
}

bool ParseFlatKeyValue(const std::string& text, const std::string& name,
                       std::map<std::string, std::string>* out, std::string* error) {
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    // strip comments that start a line or follow whitespace
    size_t hash = std::string::npos;
    for (size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
        hash = i;
        break;
      }
    }
    if (hash != std::string::npos) line.resize(hash);
    const std::string trimmed = Trim(line);
    if (trimmed.empty() || trimmed == "---") continue;
    const size_t colon = trimmed.find(':');
    if (colon == std::string::npos) {
      *error = name + ":" + std::to_string(lineno) + ": expected 'key: value', got '" + trimmed +
               "'";
      return false;
    }
    const std::string key = Trim(trimmed.substr(0, colon));
    std::string value = Trim(trimmed.substr(colon + 1));
    if (key.empty()) {
      *error = name + ":" + std::to_string(lineno) + ": empty key";
      return false;
    }
    if (value.size() >= 2 && ((value.front() == '"' && value.back() == '"') ||
                              (value.front() == '\'' && value.back() == '\''))) {
      value = value.substr(1, value.size() - 2);
    }
    if (value.empty()) {
      *error = name + ":" + std::to_string(lineno) + ": key '" + key +
               "' has no value (nested maps are not supported)";
      return false;
    }
    (*out)[key] = value;
  }
  return true;
}

bool ReadFlatKeyValueFile(const std::string& path, std::map<std::string, std::string>* out,
                          std::string* error) {
  std::ifstream f(path);
  if (!f) {
    *error = path + ": cannot open";
    return false;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  return ParseFlatKeyValue(ss.str(), path, out, error);
}

bool LoadGainsFile(const std::string& path, ControlLaw fallback, Gains* gains,
                   std::string* error) {
  std::map<std::string, std::string> kv;
  if (!ReadFlatKeyValueFile(path, &kv, error)) return false;
  ControlLaw law = fallback;
  auto it = kv.find("controller");
  if (it != kv.end() && !ParseControlLaw(it->second, &law)) {
    *error = path + ": key 'controller': unknown controller '" + it->second + "'";
    return false;
  }
  Gains g(law);
  const std::string err = g.Apply(kv);
  if (!err.empty()) {
    *error = path + ": " + err;
    return false;
  }
  *gains = g;
  return true;
}

}  // namespace quadsim
