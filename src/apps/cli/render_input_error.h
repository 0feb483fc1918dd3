// What `persontrack render` says and returns when its input (scenario, metadata, capture) is bad.
#pragma once

#include <exception>

namespace persontrack::cli {

// Prints the one-line error of `e` and returns its exit code; rethrows what it does not know.
int render_input_error(const std::exception_ptr& e);

}  // namespace persontrack::cli
