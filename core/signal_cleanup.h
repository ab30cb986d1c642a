#pragma once

#include <filesystem>

namespace yardstick {

// Paths removed when the process is ended by SIGINT or SIGTERM, so an interrupted command
// leaves no staging folder behind. The first registration installs the handlers (a signal
// already ignored stays ignored); the handler only wakes a watcher thread, which removes the
// paths outside signal context and then re-raises the signal with its default action, so the
// exit status still says which signal ended the process.
void RegisterCleanupPath(const std::filesystem::path& path);
void UnregisterCleanupPath(const std::filesystem::path& path);

}  // namespace yardstick
