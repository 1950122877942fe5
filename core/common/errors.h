// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the one error vocabulary of every layer.
#pragma once

#include <stdexcept>
#include <string>

namespace topomorph {

/// Base of every error topomorph throws on purpose; the message always names the file, field or id.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The caller handed over data that breaks a precondition: NaN, an empty or disconnected graph, ...
class InvalidInput : public Error {
 public:
  using Error::Error;
};

/// A file could not be parsed; the message names the file and the element, line or field.
class FormatError : public Error {
 public:
  using Error::Error;
};

/// An id (part, shape, group, pair) that does not exist.
class NotFound : public Error {
 public:
  using Error::Error;
};

/// A file could not be opened, created, read or written (missing file, full disk, permissions).
class IoError : public Error {
 public:
  using Error::Error;
};

/// An input file does not exist or cannot be opened for reading (sysexits EX_NOINPUT).
class MissingInput : public IoError {
 public:
  using IoError::IoError;
};

/// An output file or folder cannot be created (sysexits EX_CANTCREAT).
class CannotCreate : public IoError {
 public:
  using IoError::IoError;
};

/// The result store is inconsistent, from another run, or cannot be written.
class StoreError : public Error {
 public:
  using Error::Error;
};

namespace detail {
[[noreturn]] void throw_check_failure(const char* file, int line, const std::string& message);
}  // namespace detail

}  // namespace topomorph

/// Always-on precondition check: throws topomorph::InvalidInput naming the source location.
#define TOPOMORPH_CHECK(condition, message)                                                    \
  do {                                                                                         \
    if (!(condition)) ::topomorph::detail::throw_check_failure(__FILE__, __LINE__, (message)); \
  } while (false)
