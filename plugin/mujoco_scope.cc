#include "plugin/mujoco_scope.h"

#include <mutex>

#include <mujoco/mujoco.h>

namespace quadsim {
namespace {

thread_local std::vector<std::string> t_warnings;

void ErrorHandler(const char* msg) { throw ModelError(std::string("MuJoCo error: ") + msg); }

void WarningHandler(const char* msg) { t_warnings.emplace_back(msg); }

std::mutex g_mutex;
int g_depth = 0;
void (*g_saved_error)(const char*) = nullptr;
void (*g_saved_warning)(const char*) = nullptr;

}  // namespace

MujocoScope::MujocoScope() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_depth++ == 0) {
    g_saved_error = mju_user_error;
    g_saved_warning = mju_user_warning;
    mju_user_error = ErrorHandler;
    mju_user_warning = WarningHandler;
  }
}

MujocoScope::~MujocoScope() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (--g_depth == 0) {
    mju_user_error = g_saved_error;
    mju_user_warning = g_saved_warning;
  }
}

std::vector<std::string> TakeMujocoWarnings() {
  std::vector<std::string> out;
  out.swap(t_warnings);
  return out;
}

}  // namespace quadsim
