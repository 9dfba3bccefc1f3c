#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace tools {

Progress::Progress(std::string what, int total, bool enabled)
    : what_(std::move(what)),
      total_(total),
      enabled_(enabled && total > 1),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Advance(int count) {
  std::lock_guard lock(mutex_);
  done_ += count;
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const int decile = total_ > 0 ? 10 * done_ / total_ : 10;
  if (tty_ ? now - last_draw_ > std::chrono::milliseconds(100) : decile != last_decile_) {
    last_draw_ = now;
    last_decile_ = decile;
    Draw(false);
  }
}

void Progress::Finish() {
  std::lock_guard lock(mutex_);
  if (!enabled_ || finished_) return;
  finished_ = true;
  Draw(true);
}

void Progress::Draw(bool final_line) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done_ / elapsed : 0.0;
  const double left = rate > 0 ? (total_ - done_) / rate : 0.0;
  constexpr int kWidth = 30;
  const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
  std::string bar(filled, '=');
  if (filled < kWidth) bar += '>' + std::string(kWidth - filled - 1, ' ');
  std::fprintf(stderr, "%s[%s] %d/%d %s, %.1f/s, %s %02d:%02d%s", tty_ ? "\r" : "", bar.c_str(),
               done_, total_, what_.c_str(), rate, final_line ? "took" : "left",
               static_cast<int>(final_line ? elapsed : left) / 60,
               static_cast<int>(final_line ? elapsed : left) % 60,
               (final_line || !tty_) ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace tools
