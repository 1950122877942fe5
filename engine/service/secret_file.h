// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: reading a secret (bearer token, private key) from a file given on the command line.
#pragma once

#include <string>

namespace topomorph::engine {

/// The file's text without surrounding whitespace; warns when others may read the file.
/// \throw MissingInput when it cannot be read; InvalidInput naming `flag` when it is empty
[[nodiscard]] std::string read_secret_file(const std::string& path, const char* flag);

}  // namespace topomorph::engine
