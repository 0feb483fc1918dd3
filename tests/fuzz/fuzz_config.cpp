// libFuzzer: arbitrary text as persontrackd's YAML config (and as one --set override); the
// loader may only ever answer with a parsed config or a one-line ConfigError.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "persontrack/daemon/config.h"

using namespace persontrack::daemon;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string text(reinterpret_cast<const char*>(data), size);
    // A last line "@key=value" is also tried as a --set override, so overrides get fuzzed too.
    std::vector<Override> overrides;
    const size_t at = text.rfind("\n@");
    try {
        if (at != std::string::npos) {
            overrides.push_back(parse_override(text.substr(at + 2)));
            text.resize(at);
        }
        const DaemonConfig c = parse_config(text, "fuzz.yaml", overrides);
        // Validation promises sane ranges to the daemon: a port outside 0..65535 is a bug.
        if (c.sensor.lidar_port < 0 || c.sensor.lidar_port > 65535 || c.sensor.imu_port < 0 ||
            c.sensor.imu_port > 65535)
            __builtin_trap();
    } catch (const ConfigError& e) {
        // One line: a message with a newline would break the daemon's log and ERROR lines.
        if (std::string(e.what()).find('\n') != std::string::npos) __builtin_trap();
    }
    return 0;
}
