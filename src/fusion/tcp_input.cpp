// A daemon's TCP stream (`host:port`, numeric addresses or localhost: no name lookups), read
// line by line on a thread of its own; reconnects every 0.5 s while the daemon is away.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "persontrack/fusion/inputs.h"

namespace persontrack::fusion {
namespace {

constexpr size_t kMaxLine = 1 << 20;  // a line longer than this is no stream line: cut

int connect_to(const std::string& host, int port) {
    sockaddr_storage a{};
    socklen_t len = 0;
    auto* v4 = reinterpret_cast<sockaddr_in*>(&a);
    auto* v6 = reinterpret_cast<sockaddr_in6*>(&a);
    const std::string h = host == "localhost" ? "127.0.0.1" : host;
    if (inet_pton(AF_INET, h.c_str(), &v4->sin_addr) == 1) {
        v4->sin_family = AF_INET;
        v4->sin_port = htons(uint16_t(port));
        len = sizeof *v4;
    } else if (inet_pton(AF_INET6, h.c_str(), &v6->sin6_addr) == 1) {
        v6->sin6_family = AF_INET6;
        v6->sin6_port = htons(uint16_t(port));
        len = sizeof *v6;
    } else {
        return -1;
    }
    const int fd = ::socket(a.ss_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return -1;
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), len) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

}  // namespace

TcpInput::TcpInput(const std::string& host_port, LineQueue& q) : name_(host_port), q_(q) {
    const size_t colon = host_port.rfind(':');
    if (colon == std::string::npos || colon == 0)
        throw std::invalid_argument(host_port + ": expected HOST:PORT");
    host_ = host_port.substr(0, colon);
    if (host_.size() > 2 && host_.front() == '[' && host_.back() == ']')
        host_ = host_.substr(1, host_.size() - 2);
    try {
        port_ = std::stoi(host_port.substr(colon + 1));
    } catch (const std::exception&) {
        port_ = 0;
    }
    if (port_ <= 0 || port_ > 65535) throw std::invalid_argument(host_port + ": bad port");
    in6_addr probe{};
    if (host_ != "localhost" && inet_pton(AF_INET, host_.c_str(), &probe) != 1 &&
        inet_pton(AF_INET6, host_.c_str(), &probe) != 1)
        throw std::invalid_argument(host_port + ": a numeric address or localhost, no name lookup");
    thread_ = std::thread([this] { run(); });
}

TcpInput::~TcpInput() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
}

void TcpInput::run() {
    std::string buf;
    char chunk[65536];
    while (!stop_) {
        const int fd = connect_to(host_, port_);
        if (fd < 0) {
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
            continue;
        }
        buf.clear();
        while (!stop_) {
            pollfd p{fd, POLLIN, 0};
            if (::poll(&p, 1, 100) <= 0) continue;
            const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
            if (n <= 0) break;  // the daemon closed or is gone: reconnect
            const double now = steady_now_s();
            buf.append(chunk, size_t(n));
            size_t start = 0, nl;
            while ((nl = buf.find('\n', start)) != std::string::npos) {
                q_.push({name_, "", buf.substr(start, nl - start), now});
                start = nl + 1;
            }
            buf.erase(0, start);
            if (buf.size() > kMaxLine) buf.clear();
        }
        ::close(fd);
    }
}

}  // namespace persontrack::fusion
