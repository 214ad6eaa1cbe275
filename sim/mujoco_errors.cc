#include "sim/mujoco_errors.h"

#include <mujoco/mujoco.h>

#include <mutex>
#include <string>

#include "core/error.h"

namespace tofir::sim {
namespace {

// MuJoCo calls mju_user_error for fatal errors and expects it not to return; throwing is the
// documented way for C++ hosts to recover.
void OnMujocoError(const char* message) {
  throw core::Error(std::string("MuJoCo error: ") + message);
}

void OnMujocoWarning(const char* message) {
  throw core::Error(std::string("MuJoCo warning: ") + message);
}

}  // namespace

void InstallMujocoErrorHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = OnMujocoError;
    mju_user_warning = OnMujocoWarning;
  });
}

}  // namespace tofir::sim
