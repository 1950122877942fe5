// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: process exit codes, following sysexits.h (documented in README, "Exit codes").
#pragma once

namespace topomorph::engine {

enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 64,         ///< EX_USAGE: bad flags or arguments
  kExitDataError = 65,     ///< EX_DATAERR: malformed or invalid input data, unknown ids
  kExitNoInput = 66,       ///< EX_NOINPUT: an input file does not exist or cannot be opened
  kExitSoftware = 70,      ///< EX_SOFTWARE: internal error (a bug)
  kExitCannotCreate = 73,  ///< EX_CANTCREAT: an output cannot be created
  kExitIoError = 74,       ///< EX_IOERR: reading or writing failed (disk full, HDF5 failure)
  kExitTempFail = 75,      ///< EX_TEMPFAIL: interrupted; rerun with --resume
};

/// The exit code for the exception currently being handled (call inside a catch block).
[[nodiscard]] int exit_code_for_current_exception(const char** kind);

}  // namespace topomorph::engine
