// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph tests: a fresh temporary folder, removed with its contents at scope exit.
#pragma once

#include <filesystem>
#include <string>

namespace topomorph::testing {

class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "topomorph-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Writes text to a file (creating folders). For building test inputs.
void write_text(const std::filesystem::path& path, const std::string& text);
/// The whole file as text. \throw std::runtime_error when it cannot be read
[[nodiscard]] std::string read_text(const std::filesystem::path& path);

/// Result of running a command through the shell: exit code and captured stdout / stderr.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `command` with /bin/sh, capturing both streams.
[[nodiscard]] CommandResult run_command(const std::string& command);

}  // namespace topomorph::testing
