// Regressions found by tests/fuzz/fuzz_config.cpp: every ConfigError stays one line.
#include <catch2/catch.hpp>
#include <string>

#include "persontrack/daemon/config.h"

using namespace persontrack::daemon;

namespace {

// The message of the ConfigError the call throws ("" when it does not throw one).
template <typename F>
std::string config_error(F f) {
    try {
        f();
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

// fuzz_config crash-bafa688d: a --set whose key held newlines was echoed into a multi-line
// message; keys are now key.path characters only, and the message is one line. Its second
// find (crash in the same run) was a value holding newlines: values must be one line too.
TEST_CASE("fuzz regression: --set with a newline in the key gives a one-line error") {
    for (const std::string text :
         {"output.u\n# Errors name FILE:LINE:COL\nsensor:\n  host=x", "a b=1", "sensor.\r=1",
          "output.udp.destinations=[a, b]s_rotation_invariant: true\n    # wall_plane_rms: 0.05"}) {
        const std::string msg = config_error([&] { parse_override(text); });
        INFO(msg);
        REQUIRE(!msg.empty());
        CHECK(msg.find('\n') == std::string::npos);
        CHECK(msg.find('\r') == std::string::npos);
    }
    // Third find: yaml-cpp's message quoted the bad escape character, a raw newline; every
    // ConfigError now escapes control characters itself.
    const ConfigError e("fuzz.yaml:3:1: (file): invalid YAML: unknown escape character: \n");
    CHECK(std::string(e.what()) ==
          "fuzz.yaml:3:1: (file): invalid YAML: unknown escape character: \\n");
    // A plain key still parses, whatever its value holds.
    const Override o = parse_override("output.tcp.listen=127.0.0.1:7601");
    CHECK(o.key == "output.tcp.listen");
    CHECK(o.value == "127.0.0.1:7601");
}
