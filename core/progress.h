#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace yardstick {

// A progress line on stderr when it is a terminal; silent in logs or with quiet. Advance() is
// thread-safe and cheap; the line is redrawn at most ten times a second.
class Progress {
 public:
  Progress(std::string label, int64_t total, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Advance(int64_t n = 1);
  void Finish();

 private:
  void Draw(int64_t done, bool final_line);

  std::string label_;
  int64_t total_;
  bool enabled_;
  bool finished_ = false;
  std::atomic<int64_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// True when stderr is a terminal (progress is drawn only then).
bool StderrIsTerminal();

}  // namespace yardstick
