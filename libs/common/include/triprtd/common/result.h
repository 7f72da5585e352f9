#pragma once
/// Result type for expected failures (bad config, missing files, infeasible problems).
/// Contract violations throw instead; see check.h.

#include <expected>
#include <string>
#include <utility>

namespace triprtd {

/// An expected failure, with a message a user can act on (it names the file, key or topic).
struct Error {
  std::string message;
};

/// Value or Error. `Result<void>` for operations that only succeed or fail.
template <typename T>
using Result = std::expected<T, Error>;

/// Builds the error alternative: `return Fail("file.yaml: key: must be > 0");`.
inline std::unexpected<Error> Fail(std::string message) {
  return std::unexpected<Error>(Error{std::move(message)});
}

}  // namespace triprtd
