// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the one mapping from error types to exit codes.
#include "engine/cli/exit_codes.h"

#include <exception>
#include <new>

#include "core/common/errors.h"

namespace topomorph::engine {

int exit_code_for_current_exception(const char** kind) {
  try {
    throw;
  } catch (const MissingInput&) {
    *kind = "missing input";
    return kExitNoInput;
  } catch (const CannotCreate&) {
    *kind = "cannot create";
    return kExitCannotCreate;
  } catch (const IoError&) {
    *kind = "i/o error";
    return kExitIoError;
  } catch (const StoreError&) {
    *kind = "store error";
    return kExitIoError;
  } catch (const FormatError&) {
    *kind = "bad input";
    return kExitDataError;
  } catch (const InvalidInput&) {
    *kind = "invalid input";
    return kExitDataError;
  } catch (const NotFound&) {
    *kind = "not found";
    return kExitDataError;
  } catch (const std::bad_alloc&) {
    *kind = "out of memory";
    return kExitSoftware;
  } catch (...) {
    *kind = "internal error";
    return kExitSoftware;
  }
}

}  // namespace topomorph::engine
