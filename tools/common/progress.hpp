// A progress bar on stderr for long runs: done/total, rate and time left. On a terminal it
// redraws one line; otherwise it prints a line every 10 % so logs stay short.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace tools {

class Progress {
 public:
  Progress(std::string what, int total, bool enabled = true);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Advance(int count = 1);  // thread-safe
  void Finish();

 private:
  void Draw(bool final_line);

  std::string what_;
  int total_;
  int done_ = 0;
  int last_decile_ = -1;
  bool enabled_;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  std::mutex mutex_;
};

}  // namespace tools
