// Test helper: persontrackd on loopback with kernel-chosen ports, the ports it logged, and the
// environment a sanitized child needs. Shared by the daemon and the reliability tests.
#pragma once

#include <cstdlib>
#include <string>
#include <vector>

#include "daemon/process.h"
#include "support/paths.h"

namespace pt_test {

// persontrackd reading `meta`, bound to 127.0.0.1 with free ports; `extra` is appended.
inline std::vector<std::string> loopback_daemon_args(const std::string& meta,
                                                     const std::vector<std::string>& extra = {}) {
    std::vector<std::string> a = {
        persontrackd_bin(),      "--set", "sensor.metadata=" + meta,      "--set",
        "sensor.bind=127.0.0.1", "--set", "sensor.lidar_port=0",          "--set",
        "sensor.imu_port=0",     "--set", "output.tcp.listen=127.0.0.1:0"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

struct Ports {
    int lidar = -1, imu = -1, tcp = -1;
};

// The ports the daemon logged it bound (-1 for one not logged within timeout_s).
inline Ports wait_ports(Child& d, double timeout_s) {
    Ports p;
    p.tcp = d.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", timeout_s);
    p.lidar = d.wait_log_int(R"(receiving lidar on \S+:(\d+),)", timeout_s);
    p.imu = d.wait_log_int(R"(imu on \S+:(\d+))", timeout_s);
    return p;
}

// Under AddressSanitizer freed memory waits in a 256 MB quarantine before reuse: the child gets
// a small one so that its RSS after warm-up says what the daemon itself keeps.
inline std::vector<std::string> sanitizer_child_env() {
#if defined(__SANITIZE_ADDRESS__)
    const char* old = std::getenv("ASAN_OPTIONS");
    return {"ASAN_OPTIONS=" + std::string(old ? old : "") + (old && *old ? ":" : "") +
            "quarantine_size_mb=8:thread_local_quarantine_size_kb=256"};
#else
    return {};
#endif
}

}  // namespace pt_test
