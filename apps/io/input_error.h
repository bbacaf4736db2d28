// The one error type and the one message format of bad input in the files a user gives the
// command line (scenarios, studies, gains, wind CSV): "FILE:LINE: key 'k': what", or
// "FILE: --set k=v: key 'k': what" when the key (or a parent or child of it) was set by a
// `--set` override. The command line prints what() and exits with status 2.
#ifndef QUADSIM_APPS_INPUT_ERROR_H_
#define QUADSIM_APPS_INPUT_ERROR_H_

#include <map>
#include <stdexcept>
#include <string>

#include <yaml-cpp/yaml.h>

namespace quadsim {

// `text` with every byte a terminal could act on written as \xNN: C0 controls but newline and
// tab, DEL, the C1 controls (U+0080..U+009F), and bytes that are not valid UTF-8. Input is
// echoed in messages, and must not move the cursor, retitle the window or worse.
std::string EscapeControl(const std::string& text);

// Bad user input (input file, override, referenced file). what() is the full message, with
// control bytes escaped (EscapeControl).
struct InputError : std::runtime_error {
  explicit InputError(const std::string& what) : std::runtime_error(EscapeControl(what)) {}
};
// The name the scenario code and its callers use.
using ScenarioError = InputError;

// Throws InputError. `overrides` maps dotted keys to "key=value" as typed; the line is `node`'s,
// else `parent`'s, else 1.
[[noreturn]] void ThrowInputError(const std::string& file,
                                  const std::map<std::string, std::string>& overrides,
                                  const std::string& key, const YAML::Node& node,
                                  const YAML::Node& parent, const std::string& what);

}  // namespace quadsim

#endif  // QUADSIM_APPS_INPUT_ERROR_H_
