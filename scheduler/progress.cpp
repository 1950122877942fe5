// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: progress and ETA of a long run.
#include "scheduler/progress.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace topomorph::scheduler {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, s % 3600 / 60);
  if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(values.size()));
  const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(std::max(rank, 1.0)) - 1, 0, values.size() - 1);
  return values[k];
}

bool ProgressReporter::stderr_is_tty() {
  const char* term = std::getenv("TERM");
  return ::isatty(STDERR_FILENO) == 1 && !(term != nullptr && std::strcmp(term, "dumb") == 0);
}

ProgressReporter::ProgressReporter(std::uint64_t total, std::uint64_t already_done, Options options)
    : total_(total), already_(already_done), options_(options) {}

std::string ProgressReporter::line(std::uint64_t done, double elapsed) const {
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const std::uint64_t left = total_ > already_ + done ? total_ - already_ - done : 0;
  const double eta = rate > 0 ? static_cast<double>(left) / rate : std::numeric_limits<double>::infinity();
  const double pct = total_ > 0 ? 100.0 * static_cast<double>(already_ + done) / static_cast<double>(total_) : 100.0;
  return fmt::format("{} {}/{} ({:.1f}%), {:.2f} {}/s, ETA {}", options_.unit, already_ + done, total_, pct, rate, options_.unit,
                     format_duration(eta));
}

void ProgressReporter::update(std::uint64_t done) {
  if (options_.quiet) return;
  const auto now = Clock::now();
  const double since_draw = std::chrono::duration<double>(now - last_draw_).count();
  if (since_draw < options_.min_interval_s && already_ + done < total_) return;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (options_.is_tty) {
    std::fprintf(stderr, "\r%s\x1b[K", line(done, elapsed).c_str());
    std::fflush(stderr);
    drew_ = true;
    last_draw_ = now;
    return;
  }
  const std::uint64_t decile = total_ > 0 ? 10 * (already_ + done) / total_ : 10;
  const double since_log = std::chrono::duration<double>(now - last_log_).count();
  if (decile > last_logged_decile_ || since_log >= options_.log_interval_s) {
    spdlog::info("{}", line(done, elapsed));
    last_logged_decile_ = decile;
    last_log_ = now;
  }
  last_draw_ = now;
}

void ProgressReporter::finish() {
  if (drew_) {
    std::fprintf(stderr, "\n");
    std::fflush(stderr);
    drew_ = false;
  }
}

}  // namespace topomorph::scheduler
