#pragma once
/// @file
/// The project's one error policy (docs/RELIABILITY.md):
///  - bad user or file input throws InputError whose message names the input and the value;
///    a bad option value (command-line option, option-struct field) throws its subclass
///    UsageError, so a program can tell bad usage (exit status 2) from bad data (exit status 1);
///  - a broken internal invariant throws InternalError via FOOTHOLD_CHECK, in every build type;
///  - a legitimate "no answer" is a std::optional or a status, never an exception.

#include <sstream>
#include <stdexcept>
#include <string>

namespace foothold {

/// Bad input from a user or a file. what() is one sentence naming the input and the problem.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// A bad option value: it does not parse, is not finite, or lies outside its documented range.
/// what() names the option and the value. The `foothold` program exits with status 2 for it
/// (bad usage) and with status 1 for any other InputError (bad input data: a file missing,
/// malformed, too large or inconsistent).
class UsageError : public InputError {
 public:
  explicit UsageError(const std::string& message) : InputError(message) {}
};

/// A broken internal invariant: a bug in foothold, never the user's fault.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& message) : std::logic_error(message) {}
};

namespace internal {
[[noreturn]] void ThrowInternal(const char* condition, const char* file, int line,
                                const std::string& detail);
}  // namespace internal

}  // namespace foothold

/// Checks an internal invariant in every build type (no assert()); throws InternalError.
#define FOOTHOLD_CHECK(condition, detail)                                 \
  do {                                                                    \
    if (!(condition)) {                                                   \
      std::ostringstream foothold_check_stream_;                          \
      foothold_check_stream_ << detail;                                   \
      ::foothold::internal::ThrowInternal(#condition, __FILE__, __LINE__, \
                                          foothold_check_stream_.str());  \
    }                                                                     \
  } while (false)
