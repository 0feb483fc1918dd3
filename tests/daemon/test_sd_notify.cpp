// persontrackd under a systemd-like supervisor: NOTIFY_SOCKET is a unix datagram socket owned
// by the test, WATCHDOG_USEC asks for watchdog pings; the messages are read as systemd would.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <string>
#include <vector>

#include "daemon/line_client.h"
#include "daemon/process.h"
#include "support/paths.h"

namespace {

// The supervisor's end: a bound unix datagram socket, read with a timeout.
class NotifySocket {
public:
    explicit NotifySocket(const std::string& path) : path_(path) {
        ::unlink(path.c_str());
        fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
        sockaddr_un a{};
        a.sun_family = AF_UNIX;
        path.copy(a.sun_path, sizeof a.sun_path - 1);
        ok_ = ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    }
    ~NotifySocket() {
        ::close(fd_);
        ::unlink(path_.c_str());
    }
    bool ok() const { return ok_; }
    // One datagram ("READY=1", "STATUS=...", possibly several lines), or "" on timeout.
    std::string next(double timeout_s) {
        timeval tv{static_cast<time_t>(timeout_s),
                   static_cast<suseconds_t>((timeout_s - static_cast<long>(timeout_s)) * 1e6)};
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
        char buf[4096];
        const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
        return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
    }

private:
    std::string path_;
    int fd_ = -1;
    bool ok_ = false;
};

// True when a UDP bind of 127.0.0.1:port fails because someone holds it (the daemon).
bool udp_port_taken(int port) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    const bool taken =
        ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 && errno == EADDRINUSE;
    ::close(fd);
    return taken;
}

}  // namespace

TEST_CASE(
    "persontrackd sd_notify: READY=1 once bound, WATCHDOG=1 keeps coming, STATUS=, STOPPING=1",
    "[daemon][systemd]") {
    // Proves the Type=notify contract of the unit: READY=1 only when the TCP and UDP sockets
    // already accept, WATCHDOG=1 at about half of WATCHDOG_USEC from the pipeline loop,
    // STATUS= text, and STOPPING=1 on SIGTERM before a clean exit.
    const auto dir = pt_test::scratch_dir("sd-notify");
    const std::string sock = (dir / "notify.sock").string();
    NotifySocket notify(sock);
    REQUIRE(notify.ok());
    pt_test::Child d({pt_test::persontrackd_bin(), "--set",
                      "sensor.metadata=" +
                          (pt_test::source_dir() / "pcaps" / "office-walk-512x10.json").string(),
                      "--set", "sensor.bind=127.0.0.1", "--set", "sensor.lidar_port=0", "--set",
                      "sensor.imu_port=0", "--set", "output.tcp.listen=127.0.0.1:0", "--set",
                      "output.status_interval_s=0.25"},
                     (dir / "d.log").string(), {"NOTIFY_SOCKET=" + sock, "WATCHDOG_USEC=200000"});

    std::vector<std::string> before_ready;
    std::string msg;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < give_up) {
        msg = notify.next(1.0);
        if (msg == "READY=1") break;
        if (!msg.empty()) before_ready.push_back(msg);
    }
    REQUIRE(msg == "READY=1");
    // Ready means bound: the ports are in the log and both kinds of socket are held.
    const int tcp = d.wait_log_int(R"(track stream on tcp \S+ \(port (\d+)\))", 0.1);
    const int lidar = d.wait_log_int(R"(receiving lidar on \S+:(\d+),)", 0.1);
    REQUIRE(tcp > 0);
    REQUIRE(lidar > 0);
    CHECK(udp_port_taken(lidar));
    pt_test::LineClient client(static_cast<uint16_t>(tcp));
    CHECK(client.connected());
    for (const auto& m : before_ready) CHECK(m.rfind("STATUS=", 0) != 0);  // nothing claimed early

    // 1.5 s of supervision: watchdog pings every ~100 ms, STATUS text every 0.25 s.
    int watchdogs = 0;
    std::vector<std::string> statuses;
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
    while (std::chrono::steady_clock::now() < until) {
        msg = notify.next(0.2);
        if (msg == "WATCHDOG=1") ++watchdogs;
        if (msg.rfind("STATUS=", 0) == 0) statuses.push_back(msg);
    }
    CHECK(watchdogs >= 7);
    CHECK(watchdogs <= 30);
    REQUIRE(statuses.size() >= 3);
    CHECK(statuses.back().find("STATUS=frames ") == 0);
    CHECK(statuses.back().find("clients 1") != std::string::npos);

    d.signal(SIGTERM);
    bool stopping = false;
    for (int i = 0; i < 50 && !stopping; ++i) stopping = notify.next(0.1) == "STOPPING=1";
    CHECK(stopping);
    CHECK(d.wait(5) == 0);
}
