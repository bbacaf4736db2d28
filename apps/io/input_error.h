// The one format of bad-input messages for the YAML files a user gives the command line
// (scenarios, studies): "FILE:LINE: key 'k': what", or "FILE: --set k=v: key 'k': what" when the
// key (or a parent or child of it) was set by a `--set` override.
#ifndef QUADSIM_APPS_INPUT_ERROR_H_
#define QUADSIM_APPS_INPUT_ERROR_H_

#include <map>
#include <string>

#include <yaml-cpp/yaml.h>

namespace quadsim {

// Throws ScenarioError (apps/io/scenario.h). `overrides` maps dotted keys to "key=value" as typed;
// the line is `node`'s, else `parent`'s, else 1.
[[noreturn]] void ThrowInputError(const std::string& file,
                                  const std::map<std::string, std::string>& overrides,
                                  const std::string& key, const YAML::Node& node,
                                  const YAML::Node& parent, const std::string& what);

}  // namespace quadsim

#endif  // QUADSIM_APPS_INPUT_ERROR_H_
