// Named gains and options of the cascade controllers (BSMC, SMC, BSC), their file format and
// the switching functions (docs/control.md).
//
// Every controller has 6 channels (x, y, z, phi, theta, psi) and a few gain families. A gain is
// named "<family>_<channel>", e.g. "c_phi", "mu_z", "lambda_x". The numeric gains, in the order
// of Names(), form the vector that PSO searches. Besides them every controller accepts:
//   switch_<channel>:   sign | sat | tanh        switching function of that loop
//   boundary_<channel>: Phi > 0 [same unit as the sliding variable], for sat(s/Phi), tanh(s/Phi)
//   differentiator:     backward | filter        how eta_dot_des, eta_ddot_des are obtained
//   filter_wn:          rad/s (default 200)      second-order filter natural frequency
//   filter_zeta:        (default 1)              second-order filter damping
//   psi_source:         reference | measured     psi used in (3.47)/(3.48) (docs/reproduction.md: reference)
//   negative_thrust:    divide | level           U_x, U_y when the unclamped T <= 0 (see
//                                                controller/control/cascade_controller.h)
//
// Families:
//   bsmc: c, k, h, mu  (thesis (4.12)/(4.35)/(4.52), Table 5-2; 24 gains)
//   smc:  lambda, k    (s = e_dot + lambda e;  acceleration = ref_ddot - lambda e_dot - k sw(s))
//   bsc:  c1, c2       (e2 = e_dot + c1 e;     acceleration = ref_ddot - c1 e_dot - e - c2 e2)
// All gains must be >= 0 and finite.
#ifndef QUADSIM_CONTROLLER_GAINS_H_
#define QUADSIM_CONTROLLER_GAINS_H_

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace quadsim {

// Loop channels, in the order of the metrics.
enum Channel { kChX = 0, kChY = 1, kChZ = 2, kChPhi = 3, kChTheta = 4, kChPsi = 5 };
// "x", "y", "z", "phi", "theta", "psi".
const char* ChannelSuffix(int channel);

enum class SwitchingType { kSign, kSat, kTanh };
const char* ToString(SwitchingType type);
bool ParseSwitchingType(const std::string& text, SwitchingType* type);

// A switching function sw(s): sign(s), sat(s / boundary) or tanh(s / boundary).
struct Switching {
  SwitchingType type = SwitchingType::kSign;
  double boundary = 0.1;  // Phi, > 0 (unused for sign)
  // sign: sign(s); sat: s / boundary clipped to [-1, 1]; tanh: tanh(s / boundary). Inline: the
  // law calls it for every channel at every integrator stage.
  double Apply(double s) const {
    switch (type) {
      case SwitchingType::kSat: {
        const double v = s / boundary;
        return v > 1.0 ? 1.0 : (v < -1.0 ? -1.0 : v);
      }
      case SwitchingType::kTanh:
        return std::tanh(s / boundary);
      case SwitchingType::kSign:
      default:
        return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
    }
  }
  // True when |s| >= boundary (sat/tanh) or s != 0 (sign): where sw(s) = sign(s) (sat) exactly.
  bool OutsideLayer(double s) const;
};

enum class DifferentiatorType { kBackward, kFilter };

// Options shared by every cascade controller.
struct ControllerOptions {
  DifferentiatorType differentiator = DifferentiatorType::kBackward;
  double filter_wn = 200.0;   // rad/s
  double filter_zeta = 1.0;   // -
  bool psi_from_reference = true;  // (3.47)/(3.48) with psi_des (true) or the measured psi
  bool divide_negative_thrust = true;  // U_x = m a_x / T also for T < 0 (thesis behaviour)
};

enum class ControlLaw { kBsmc, kSmc, kBsc };
const char* ToString(ControlLaw law);
bool ParseControlLaw(const std::string& text, ControlLaw* law);

class Gains {
 public:
  // The defaults of a law (Default(law)).
  explicit Gains(ControlLaw law = ControlLaw::kBsmc);
  // Thesis Table 5-2, sat(s/0.1) in x, y, z and sign in phi, theta, psi (docs/reproduction.md).
  static Gains BsmcThesis();
  // Hand-set baselines that fly the thesis circle at 1.5 kg (apps/gains/smc.yaml, bsc.yaml).
  static Gains SmcDefault();
  static Gains BscDefault();
  // The default gains of a law (the three above).
  static Gains Default(ControlLaw law);

  ControlLaw law() const { return law_; }
  // Gain families of the law, e.g. {"c", "k", "h", "mu"}.
  const std::vector<std::string>& Families() const;
  // Numeric gain names in vector order: for each family, phi, theta, psi, x, y, z.
  std::vector<std::string> Names() const;
  int size() const { return static_cast<int>(values_.size()); }

  // Gain of family index f (order of Families()) for a channel (enum Channel).
  double Get(int family, int channel) const { return values_[family * 6 + Slot(channel)]; }
  void Set(int family, int channel, double v) { values_[family * 6 + Slot(channel)] = v; }
  // A channel's gains in one lookup: ChannelGains(channel)[6 * family] == Get(family, channel)
  // (the law reads every channel's gains at every integrator stage).
  const double* ChannelGains(int channel) const { return values_.data() + Slot(channel); }

  // By name: numeric gains (Names()), "boundary_<ch>", "filter_wn", "filter_zeta".
  // Return false for an unknown name (SetByName also for a negative or non-finite value).
  bool SetByName(const std::string& name, double value);
  bool GetByName(const std::string& name, double* value) const;

  // The numeric gains as a vector in Names() order (for PSO), and back (no validation).
  Eigen::VectorXd ToVector() const;
  void FromVector(const Eigen::VectorXd& v);

  // Applies string parameters (any key of the file comment, plus "controller" which must name
  // this law if present). Returns "" or an error naming the key and what is wrong.
  std::string Apply(const std::map<std::string, std::string>& params);
  // Every key and value, formatted with full precision (round-trips through Apply).
  std::map<std::string, std::string> ToParamMap() const;
  // Empty when valid, else a message naming the offending gain.
  std::string Validate() const;

  std::array<Switching, 6> switching;  // per channel (enum Channel)
  ControllerOptions options;

 private:
  struct Raw {};
  Gains(ControlLaw law, Raw);  // zero gains, default switching
  // channel (x..psi) -> slot in a family (phi, theta, psi, x, y, z)
  static int Slot(int channel) { return (channel + 3) % 6; }
  ControlLaw law_;
  std::vector<double> values_;
};

// A tiny parser for flat "key: value" files (one pair a line, '#' comments, blank lines,
// optional quotes around the value). Returns false and sets *error ("<name>:<line>: ...").
bool ParseFlatKeyValue(const std::string& text, const std::string& name,
                       std::map<std::string, std::string>* out, std::string* error);
// Reads a file with ParseFlatKeyValue. Returns false and sets *error (naming the file).
bool ReadFlatKeyValueFile(const std::string& path, std::map<std::string, std::string>* out,
                          std::string* error);
// Loads a gains file: "controller: <law>" selects the law (default: `fallback`), then the rest
// is applied on top of that law's defaults. Returns false and sets *error.
bool LoadGainsFile(const std::string& path, ControlLaw fallback, Gains* gains, std::string* error);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_GAINS_H_
