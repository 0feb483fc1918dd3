// TCP fan-out: greeting first, every line to readers in order, a stuck client bounded and cut off.
#include <algorithm>
#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <catch2/catch.hpp>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "daemon/line_client.h"
#include "persontrack/output/tcp_server.h"

using persontrack::output::TcpServer;
using persontrack::output::TcpServerOptions;

namespace {

struct ServerThread {
    boost::asio::io_context io;
    boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work{
        io.get_executor()};
    std::unique_ptr<TcpServer> server;
    std::thread thread;

    explicit ServerThread(
        const TcpServerOptions& o, TcpServer::Greeting greeting = [] {
            return std::vector<std::string>{"{\"class\":\"VERSION\"}"};
        }) {
        server = std::make_unique<TcpServer>(io, o, std::move(greeting));
        thread = std::thread([this] { io.run(); });
    }
    ~ServerThread() {
        server->shutdown();
        server.reset();
        work.reset();
        io.run_for(std::chrono::seconds(0));
        thread.join();
    }
    bool wait_clients(int n) {
        for (int i = 0; i < 500 && server->counters().clients != n; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        return server->counters().clients == n;
    }
};

}  // namespace

TEST_CASE("15 reading clients get every line while a 16th never reads", "[tcp]") {
    // Proves per-client queues: a stuck client loses lines and is disconnected, the others get
    // every line in order, and no client's queue grows past queue_lines (+1 for the notice).
    TcpServerOptions o;
    o.listen = "127.0.0.1:0";
    o.max_clients = 16;
    o.queue_lines = 64;
    o.disconnect_dropped = 200;
    ServerThread st(o);
    const uint16_t port = st.server->port();
    REQUIRE(port != 0);

    pt_test::LineClient stuck(port, 4096);
    std::vector<std::unique_ptr<pt_test::LineClient>> readers;
    for (int i = 0; i < 15; ++i) readers.push_back(std::make_unique<pt_test::LineClient>(port));
    REQUIRE(st.wait_clients(16));

    const int kLines = 1500;
    const std::string pad(2000, 'x');  // 3 MB in all: far beyond the stuck client's buffers
    std::vector<std::atomic<int>> got(readers.size());
    std::vector<bool> in_order(readers.size(), true);
    std::vector<std::thread> threads;
    for (size_t r = 0; r < readers.size(); ++r)
        threads.emplace_back([&, r] {
            std::string line;
            REQUIRE(readers[r]->read_line(line));
            CHECK(line == "{\"class\":\"VERSION\"}");
            for (int i = 0; i < kLines && readers[r]->read_line(line); ++i) {
                if (line != "{\"n\":" + std::to_string(i) + ",\"p\":\"" + pad + "\"}")
                    in_order[r] = false;
                ++got[r];
            }
        });
    // Paced by the slowest reader (at most half a queue ahead of it), so a machine slowed by
    // sanitizers or other jobs tests the same thing: only the stuck client falls behind.
    auto slowest = [&] {
        int m = kLines;
        for (const auto& g : got) m = std::min(m, g.load());
        return m;
    };
    for (int i = 0; i < kLines; ++i) {
        for (int w = 0; w < 2000 && slowest() < i - int(o.queue_lines) / 2; ++w)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        st.server->publish("{\"n\":" + std::to_string(i) + ",\"p\":\"" + pad + "\"}");
        std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
    for (auto& t : threads) t.join();
    for (size_t r = 0; r < readers.size(); ++r) {
        CHECK(got[r].load() == kLines);
        CHECK(in_order[r]);
    }
    const auto& c = st.server->counters();
    CHECK(c.slow_disconnects == 1);
    CHECK(c.dropped_lines >= 200);
    CHECK(c.peak_queue <= o.queue_lines + 1);
    CHECK(st.wait_clients(15));
}

TEST_CASE("a client that falls behind is told with an ERROR line", "[tcp]") {
    // Proves the drop notice: after its queue overflowed, the client's next line is an ERROR
    // naming how many lines it lost, then the stream continues.
    TcpServerOptions o;
    o.listen = "127.0.0.1:0";
    o.queue_lines = 8;
    o.disconnect_dropped = 1000000;
    o.send_buffer_bytes = 4096;
    ServerThread st(o);
    pt_test::LineClient slow(st.server->port(), 4096);
    REQUIRE(st.wait_clients(1));
    const std::string pad(4000, 'y');
    for (int i = 0; i < 300; ++i)
        st.server->publish("{\"n\":" + std::to_string(i) + ",\"p\":\"" + pad + "\"}");
    // Published once the client has started draining, so it is queued rather than dropped.
    std::thread late([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        st.server->publish("{\"n\":\"last\"}");
    });
    std::string line;
    bool saw_error = false, saw_last = false;
    int lines = 0;
    while (!saw_last && slow.read_line(line)) {
        ++lines;
        if (line.find("\"class\":\"ERROR\"") != std::string::npos &&
            line.find("client too slow") != std::string::npos)
            saw_error = true;
        if (line == "{\"n\":\"last\"}") saw_last = true;
    }
    late.join();
    CHECK(saw_error);
    CHECK(saw_last);
    CHECK(lines < 300);  // some lines were really dropped
    CHECK(st.server->counters().dropped_lines > 0);
}

TEST_CASE("connections past max_clients are refused with an ERROR line", "[tcp]") {
    TcpServerOptions o;
    o.listen = "127.0.0.1:0";
    o.max_clients = 2;
    ServerThread st(o);
    pt_test::LineClient a(st.server->port()), b(st.server->port());
    REQUIRE(st.wait_clients(2));
    pt_test::LineClient c(st.server->port());
    std::string line;
    REQUIRE(c.read_line(line));
    CHECK(line.find("too many clients") != std::string::npos);
    CHECK_FALSE(c.read_line(line));
    CHECK(c.eof());
    CHECK(st.server->counters().refused == 1);
}

TEST_CASE("shutdown flushes queued lines then closes every client", "[tcp]") {
    // Proves the clean close on SIGTERM: lines published before shutdown arrive, then EOF.
    TcpServerOptions o;
    o.listen = "127.0.0.1:0";
    ServerThread st(o);
    pt_test::LineClient a(st.server->port());
    REQUIRE(st.wait_clients(1));
    for (int i = 0; i < 20; ++i) st.server->publish("{\"n\":" + std::to_string(i) + "}");
    st.server->shutdown();
    std::string line;
    int n = 0;
    while (a.read_line(line)) ++n;
    CHECK(n == 21);  // VERSION + 20
    CHECK(a.eof());
}

TEST_CASE("a new client gets every greeting line first, then the stream", "[tcp]") {
    // Proves the greeting is asked for each client and all its lines (VERSION, then the
    // conditions holding now, e.g. no data from the sensor) arrive before published lines.
    TcpServerOptions o;
    o.listen = "127.0.0.1:0";
    std::atomic<int> asked{0};
    ServerThread st(o, [&asked] {
        ++asked;
        return std::vector<std::string>{"{\"class\":\"VERSION\"}",
                                        "{\"class\":\"ERROR\",\"message\":\"no data\"}"};
    });
    pt_test::LineClient a(st.server->port());
    REQUIRE(st.wait_clients(1));
    st.server->publish("{\"n\":1}");
    std::string line;
    REQUIRE(a.read_line(line));
    CHECK(line == "{\"class\":\"VERSION\"}");
    REQUIRE(a.read_line(line));
    CHECK(line == "{\"class\":\"ERROR\",\"message\":\"no data\"}");
    REQUIRE(a.read_line(line));
    CHECK(line == "{\"n\":1}");
    CHECK(asked == 1);
}

TEST_CASE("listening on a bad address fails with a clear message", "[tcp]") {
    boost::asio::io_context io;
    TcpServerOptions o;
    o.listen = "127.0.0.1";
    CHECK_THROWS_WITH(TcpServer(io, o, {}), "tcp listen 127.0.0.1: expected HOST:PORT");
}
