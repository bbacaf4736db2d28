// MuJoCo's process-wide error and warning handlers, installed only while quadsim calls MuJoCo.
//
// MuJoCo's default error handler calls exit(); quadsim's throws ModelError instead, and its
// warning handler records the warning for the calling thread (TakeMujocoWarnings) without
// printing anything. A MujocoScope installs both and, when the last scope alive in the process
// ends, puts back the handlers that were there before the first one began, so that a program
// linking quadsim keeps its own handlers. Scopes nest and may be alive on many threads at once
// (reference counted under a mutex). Every quadsim entry point that calls MuJoCo holds one
// (QuadModel's loaders and setters, MujocoPlant for its whole life).
#ifndef QUADSIM_PLUGIN_MUJOCO_SCOPE_H_
#define QUADSIM_PLUGIN_MUJOCO_SCOPE_H_

#include <stdexcept>
#include <string>
#include <vector>

namespace quadsim {

// Thrown for a model quadsim cannot fly, and for a MuJoCo error inside a scope; the message
// names the file/element and the problem.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class MujocoScope {
 public:
  MujocoScope();
  ~MujocoScope();
  MujocoScope(const MujocoScope&) = delete;
  MujocoScope& operator=(const MujocoScope&) = delete;
};

// MuJoCo warnings (mju_warning) raised on the calling thread inside a scope since the last
// call, oldest first.
std::vector<std::string> TakeMujocoWarnings();

}  // namespace quadsim

#endif  // QUADSIM_PLUGIN_MUJOCO_SCOPE_H_
