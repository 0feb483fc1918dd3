// "HOST:PORT" and "[V6]:PORT" text, as used in the config for listen and destination addresses.
#pragma once

#include <string>

namespace persontrack::output {

// Splits without resolving; false when malformed (no port, port > 65535, bare IPv6).
bool split_host_port(const std::string& text, std::string& host, int& port);

}  // namespace persontrack::output
