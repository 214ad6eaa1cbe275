// MuJoCo reports errors and warnings through global callbacks; tofir turns them into
// core::Error (STYLE.md "One error policy"). Install once before using MuJoCo.
#pragma once

namespace tofir::sim {

// Idempotent and thread-safe.
void InstallMujocoErrorHandlers();

}  // namespace tofir::sim
