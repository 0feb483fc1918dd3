// A UDP socket on a free loopback port that collects what the code under test sends it.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace pt_test {

struct UdpListener {
    int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    uint16_t port = 0;
    explicit UdpListener(double recv_timeout_s = 1.0) {
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
        socklen_t len = sizeof a;
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
        port = ntohs(a.sin_port);
        const auto us = static_cast<long>(recv_timeout_s * 1e6);
        timeval tv{us / 1000000, us % 1000000};
        ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    }
    ~UdpListener() { ::close(fd); }
    UdpListener(const UdpListener&) = delete;
    UdpListener& operator=(const UdpListener&) = delete;

    // One datagram, or false when none came within the receive timeout.
    bool recv(std::string& out) {
        char buf[65536];
        const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
        if (n < 0) return false;
        out.assign(buf, static_cast<size_t>(n));
        return true;
    }
    // Every datagram that arrives within seconds.
    std::vector<std::string> collect(double seconds) {
        std::vector<std::string> out;
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        std::string d;
        while (std::chrono::steady_clock::now() < end)
            if (recv(d)) out.push_back(d);
        return out;
    }
};

}  // namespace pt_test
