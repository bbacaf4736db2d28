// The one reader of the YAML input files (scenarios, studies: sweep and tune, gains files): reads
// one map of keys at a time, checks types and ranges, refuses unknown keys, resolves relative
// paths against the file's folder, and reports bad input as InputError with the message
//   FILE:LINE: key 'a.b': problem
// (or "FILE: --set a.b=v: key 'a.b': problem" for a key set on the command line), see
// apps/io/input_error.h.
#ifndef QUADSIM_APPS_INPUT_READER_H_
#define QUADSIM_APPS_INPUT_READER_H_

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "apps/io/input_error.h"
#include "controller/control/gains.h"

namespace quadsim {

// Limits of the input files (apps/scenarios/README.md, apps/studies/README.md).
constexpr std::size_t kMaxInputBytes = 1 << 20;  // 1 MB per scenario, study or gains file
// Nodes of a file (or of one --set value) counted with every alias (*name) expanded to a copy of
// its anchor's value. A file of kMaxInputBytes without aliases has fewer (a node takes at least
// two bytes: a value and a separator), so only aliases reach it: the readers, the metrics echo
// and a study's flights then walk a bounded tree.
constexpr std::size_t kMaxExpandedNodes = 1000000;

// The whole text of an input file: a regular file (a named pipe or a folder is refused without
// waiting on it) of at most `max_bytes`. Throws InputError "PATH:0: key '(file)': problem".
std::string ReadInputFile(const std::string& path, const std::string& what,
                          std::size_t max_bytes = kMaxInputBytes);

class InputReader {
 public:
  // Every map key of the file and of the overrides must be a plain name, once per map (else
  // InputError naming both lines).
  // Loads `path` and applies `overrides` ("a.b=value", value parsed as YAML). `what` names the
  // kind of file in messages ("scenario file", "study file"). Throws InputError when the file
  // cannot be read or parsed or the top level is not a map.
  // Relative paths in the file resolve against its folder; paths given by `overrides` (typed on
  // the command line) against `set_dir`, "" meaning the working folder.
  static InputReader Load(const std::string& path, const std::vector<std::string>& overrides,
                          const std::string& what, const std::string& set_dir = "");
  // Reads YAML text; relative paths resolve against `dir` (those of `overrides` against
  // `set_dir`, "" = the working folder), messages name `file`.
  static InputReader Parse(const std::string& text, const std::string& file,
                           const std::string& dir, const std::vector<std::string>& overrides,
                           const std::string& set_dir = "");

  const std::string& file() const { return *file_; }
  const std::string& dir() const { return *dir_; }
  const YAML::Node& node() const { return node_; }
  // "prefix.k" (or "k" at the top level).
  std::string Key(const std::string& k) const;

  // The child (undefined when absent or null); marks k as known.
  YAML::Node Get(const std::string& k);
  bool Has(const std::string& k);
  double Number(const std::string& k, double def, double lo, double hi, bool lo_open = false);
  std::optional<double> OptionalNumber(const std::string& k, double lo, double hi,
                                       bool lo_open = false);
  long long Integer(const std::string& k, long long def, long long lo, long long hi);
  bool Bool(const std::string& k, bool def);
  std::string String(const std::string& k, const std::string& def);
  std::string Choice(const std::string& k, const std::string& def,
                     const std::vector<std::string>& choices);
  Eigen::VectorXd Vector(const std::string& k, const Eigen::VectorXd& def);
  Eigen::Vector3d Vec3(const std::string& k, const Eigen::Vector3d& def);
  // A path relative to the file's folder (to the overrides' folder when a --set gave it); must
  // name an existing regular file. `def` when absent.
  std::string ExistingFile(const std::string& k, const std::string& def = "");
  // A nested map (must be present and a map).
  InputReader Child(const std::string& k);
  // Reader for an arbitrary node under this one (list elements): key names it in messages.
  InputReader Sub(const YAML::Node& node, const std::string& key) const;

  // Converters with messages naming `k` under this reader.
  double ToNumber(const std::string& k, const YAML::Node& n) const;
  std::vector<double> ToNumbers(const std::string& k, const YAML::Node& n) const;
  Eigen::VectorXd ToVector(const std::string& k, const YAML::Node& n, int size) const;
  std::string ToScalar(const std::string& k, const YAML::Node& n) const;
  void CheckRange(const std::string& k, const YAML::Node& n, double v, double lo, double hi,
                  bool lo_open) const;

  [[noreturn]] void Fail(const std::string& k, const YAML::Node& n, const std::string& what) const;
  // The prefix of Fail's message, "FILE:LINE: key 'prefix.k': " (or the --set that gave it), for
  // a problem found after reading (the model, a law's first output).
  std::string Where(const std::string& k, const YAML::Node& n) const;
  // The keys of this map in file order (every key is a plain name: Parse refuses others).
  std::vector<std::string> Keys() const;
  // Refuses every key of the map that no Get/Has asked for.
  void Finish() const;

  static std::string Describe(const YAML::Node& n);
  // A path relative to dir() (absolute paths unchanged).
  std::string Resolve(const std::string& p) const;

 private:
  // The keys asked for, per level ("" = top, "video", "faults[0]"), shared by the readers of one
  // file: an unknown key that is a known key of another level is told where it belongs.
  using Levels = std::map<std::string, std::set<std::string>>;
  InputReader(std::shared_ptr<const std::string> file, std::shared_ptr<const std::string> dir,
              YAML::Node node, std::string prefix,
              std::shared_ptr<const std::map<std::string, std::string>> overrides,
              std::shared_ptr<const std::string> set_dir, std::shared_ptr<Levels> levels);
  // The --set text that gave key `k` (or a parent of it), null when the file did.
  const std::string* SetBy(const std::string& k) const;
  std::shared_ptr<const std::string> file_, dir_, set_dir_;
  std::shared_ptr<Levels> levels_;
  // ": did you mean 'x'?" or where a key of another level belongs ("" when nothing is close).
  std::string Suggestion(const std::string& k) const;
  YAML::Node node_;
  std::string prefix_;
  std::shared_ptr<const std::map<std::string, std::string>> overrides_;  // key -> "key=value"
  std::set<std::string> known_;
};

// Reads a gains file (apps/gains/*.yaml: flat `name: value` keys, `controller` naming the law;
// `fallback` when it does not) with the input reader: a regular file of at most 1 MB, plain
// unique keys, one value per key. Throws InputError "GAINS_FILE:LINE: key 'k': problem".
Gains LoadGains(const std::string& path, ControlLaw fallback);
// Same, from the text of a gains file; messages name `file`.
Gains ParseGains(const std::string& text, const std::string& file, ControlLaw fallback);

// A YAML node as the text of a `--set key=value` value (flow style, one line).
std::string YamlFlow(const YAML::Node& n);

}  // namespace quadsim

#endif  // QUADSIM_APPS_INPUT_READER_H_
