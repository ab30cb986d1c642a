#include "core/signal_cleanup.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace yardstick {
namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM};

// One per process that registered a path: a fork()ed child (a test, say) inherits the
// handlers but not the watcher thread, so it builds its own on its first registration.
struct Registry {
  pid_t owner = 0;
  int pipe[2] = {-1, -1};
  std::mutex mutex;
  std::vector<fs::path> paths;
};

std::atomic<Registry*> g_registry{nullptr};  // never freed: the watcher may outlive main()

// Async-signal-safe: one byte (the signal number) to this process's watcher; a process without
// one (a child forked after the handlers went in) ends with the signal's default action.
void OnSignal(int signal_number) {
  const int saved_errno = errno;
  const Registry* registry = g_registry.load();
  if (registry == nullptr || registry->owner != ::getpid()) {
    std::signal(signal_number, SIG_DFL);
    std::raise(signal_number);
    errno = saved_errno;
    return;
  }
  const unsigned char byte = static_cast<unsigned char>(signal_number);
  [[maybe_unused]] const ssize_t ignored = ::write(registry->pipe[1], &byte, 1);
  errno = saved_errno;
}

void Watch(Registry* registry) {
  unsigned char byte = 0;
  while (::read(registry->pipe[0], &byte, 1) != 1) {
    if (errno != EINTR) return;
  }
  {
    std::lock_guard<std::mutex> lock(registry->mutex);
    for (const fs::path& path : registry->paths) {
      // Workers may still be adding files while the tree goes: a few passes finish it.
      std::error_code ec;
      for (int pass = 0; pass < 5 && fs::symlink_status(path, ec).type() != fs::file_type::not_found; ++pass) {
        fs::remove_all(path, ec);
      }
    }
  }
  std::signal(byte, SIG_DFL);
  std::raise(byte);
}

Registry* ThisProcessRegistry() {
  Registry* registry = g_registry.load();
  if (registry != nullptr && registry->owner == ::getpid()) return registry;
  static std::mutex install;
  std::lock_guard<std::mutex> lock(install);
  registry = g_registry.load();
  if (registry != nullptr && registry->owner == ::getpid()) return registry;
  registry = new Registry;
  registry->owner = ::getpid();
  if (::pipe2(registry->pipe, O_CLOEXEC) != 0) return registry;  // no cleanup then; the command still runs
  std::thread(Watch, registry).detach();
  g_registry.store(registry);
  for (const int signal_number : kSignals) {
    struct sigaction old {};
    ::sigaction(signal_number, nullptr, &old);
    if (old.sa_handler == SIG_IGN) continue;  // e.g. SIGINT of a background job: keep ignoring it
    struct sigaction action {};
    action.sa_handler = OnSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    ::sigaction(signal_number, &action, nullptr);
  }
  return registry;
}

}  // namespace

void RegisterCleanupPath(const fs::path& path) {
  Registry* registry = ThisProcessRegistry();
  std::lock_guard<std::mutex> lock(registry->mutex);
  registry->paths.push_back(path);
}

void UnregisterCleanupPath(const fs::path& path) {
  Registry* registry = ThisProcessRegistry();
  std::lock_guard<std::mutex> lock(registry->mutex);
  const auto it = std::find(registry->paths.begin(), registry->paths.end(), path);
  if (it != registry->paths.end()) registry->paths.erase(it);
}

}  // namespace yardstick
