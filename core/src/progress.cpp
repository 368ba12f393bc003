#include "throwkit/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace throwkit {

namespace {
// On a terminal the bar redraws in place (\r) at most every 100 ms. When stderr is a file or a
// pipe (CI logs, `2> log`), carriage returns would pile up on one huge line: print a plain line at
// most every 10 s instead, and the final line without \r.
bool stderr_is_tty() {
  static const bool tty = ::isatty(::fileno(stderr)) == 1;
  return tty;
}
constexpr long long kTtyIntervalNs = 100'000'000LL;
constexpr long long kLogIntervalNs = 10'000'000'000LL;
}  // namespace

Progress::Progress(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::add(std::size_t n) {
  done_ += n;
  if (!enabled_) return;
  auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                 std::chrono::steady_clock::now() - start_).count();
  long long last = last_draw_ns_.load();
  if (now - last < (stderr_is_tty() ? kTtyIntervalNs : kLogIntervalNs)) return;
  if (!last_draw_ns_.compare_exchange_strong(last, now)) return;
  draw(false);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  finished_ = true;
  if (enabled_) {
    std::size_t d = done_.load();
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (stderr_is_tty())
      std::fprintf(stderr, "\r%s [%s] %zu/%zu  %.2f s\n", label_.c_str(),
                   std::string(30, '#').c_str(), d, total_, secs);
    else
      std::fprintf(stderr, "%s: done %zu/%zu  %.2f s\n", label_.c_str(), d, total_, secs);
  }
}

void Progress::draw(bool) {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  std::size_t d = done_.load();
  double frac = total_ ? static_cast<double>(d) / static_cast<double>(total_) : 1.0;
  if (frac > 1) frac = 1;
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (!stderr_is_tty()) {
    std::fprintf(stderr, "%s: %zu/%zu (%.0f%%)  %.1f s\n", label_.c_str(), d, total_, frac * 100, secs);
    std::fflush(stderr);
    return;
  }
  int filled = static_cast<int>(frac * 30);
  std::fprintf(stderr, "\r%s [%s%s] %3.0f%%  %.1f s", label_.c_str(),
               std::string(filled, '#').c_str(), std::string(30 - filled, '.').c_str(), frac * 100,
               secs);
  std::fflush(stderr);
}

}  // namespace throwkit
