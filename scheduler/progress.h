// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: progress and ETA of a long run, on stderr (ECOSYSTEM-NOTES 10: no library for it).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace topomorph::scheduler {

/// Rate-limited progress: on a TTY one line redrawn with '\r' (done/total, units/s, ETA); otherwise
/// a plain spdlog line every 10% or 30 s. Thread-safety: one thread.
class ProgressReporter {
 public:
  struct Options {
    bool is_tty = false;  ///< redraw a live line (stderr is a terminal and TERM is not dumb)
    bool quiet = false;   ///< no progress at all
    double min_interval_s = 0.5;
    double log_interval_s = 30.0;
    std::string unit = "pairs";  ///< what is counted, e.g. "pairs" or "paths"
  };
  ProgressReporter(std::uint64_t total, std::uint64_t already_done, Options options);
  /// `done` counts units finished in this run (committed or not).
  void update(std::uint64_t done);
  /// Ends the live line.
  void finish();

  /// True when stderr is a terminal worth redrawing (not TERM=dumb).
  [[nodiscard]] static bool stderr_is_tty();

 private:
  using Clock = std::chrono::steady_clock;
  [[nodiscard]] std::string line(std::uint64_t done, double elapsed) const;
  std::uint64_t total_;
  std::uint64_t already_;
  Options options_;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_draw_ = start_;
  Clock::time_point last_log_ = start_;
  std::uint64_t last_logged_decile_ = 0;
  bool drew_ = false;
};

/// "1h02m", "3m05s", "12s".
[[nodiscard]] std::string format_duration(double seconds);

/// Percentile (0..100) of `values` by nearest rank; 0 when empty. Sorts a copy.
[[nodiscard]] double percentile(std::vector<double> values, double p);

}  // namespace topomorph::scheduler
