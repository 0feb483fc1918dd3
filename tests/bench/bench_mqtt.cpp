// What output.mqtt costs (docs/mqtt.md): the pipeline thread's side of publishing a TRACKS line
// (MqttSink::publish_line: a mutex and an append), with no broker and with a local mosquitto;
// and one line's way sink -> broker -> subscriber on loopback (QoS 0 and QoS 1).
//
//   build/bench_mqtt            # needs Debian's mosquitto for the broker cases
#include <benchmark/benchmark.h>

#include <string>

#include "../support/mqtt_broker.h"
#include "persontrack/output/mqtt_sink.h"

namespace {

using persontrack::output::MqttSink;
using persontrack::output::MqttSinkOptions;

// A TRACKS line of about 2 KB: ten tracks.
std::string tracks_line() {
    std::string line = R"({"class":"TRACKS","frame_id":1,"tracks":[)";
    for (int i = 0; i < 10; ++i)
        line += std::string(i ? "," : "") + R"({"id":)" + std::to_string(i) +
                R"(,"state":"confirmed","x":1.234,"y":-2.345,"z":0.9,"vx":0.5,"vy":0.1,)" +
                R"("w":0.5,"l":0.4,"h":1.75,"age":120,"missed":0,"points":310,"pad":")" +
                std::string(40, 'x') + "\"}";
    return line + "]}";
}

MqttSinkOptions options(int port) {
    MqttSinkOptions o;
    o.broker.host = "127.0.0.1";
    o.broker.port = port;
    o.client_id = "bench-mqtt-" + std::to_string(::getpid());
    o.topic_prefix = "bench";
    return o;
}

struct Local {
    std::filesystem::path dir = [] {
        const auto d = std::filesystem::temp_directory_path() /
                       ("persontrack-bench-mqtt-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    pt_test::Broker broker{dir};
    bool up = !pt_test::mosquitto_bin().empty() && broker.start();
};

void BM_publish_no_broker(benchmark::State& state) {
    MqttSink sink(options(pt_test::free_tcp_port()));
    const std::string line = tracks_line();
    for (auto _ : state) sink.publish_line(line);
    state.counters["dropped"] = static_cast<double>(sink.counters().dropped);
}
BENCHMARK(BM_publish_no_broker);

void BM_publish_local_broker(benchmark::State& state) {
    Local local;
    if (!local.up) return state.SkipWithError("mosquitto is not installed");
    MqttSink sink(options(local.broker.port()));
    pt_test::wait_until([&] { return sink.counters().connected; }, 5);
    const std::string line = tracks_line();
    for (auto _ : state) sink.publish_line(line);
    const auto c = sink.counters();
    state.counters["published"] = static_cast<double>(c.published);
    state.counters["dropped"] = static_cast<double>(c.dropped);
}
BENCHMARK(BM_publish_local_broker);

// One line at a time, published and waited for at the subscriber: the way through the broker.
void round_trip(benchmark::State& state, const char* cls) {
    Local local;
    if (!local.up) return state.SkipWithError("mosquitto is not installed");
    pt_test::Subscriber sub(local.broker.port(),
                            std::string("bench/") + (cls[0] == 'T' ? "tracks" : "counts"));
    sub.wait_subscribed(5);
    MqttSink sink(options(local.broker.port()));
    pt_test::wait_until([&] { return sink.counters().connected; }, 5);
    std::string line = tracks_line();
    line.replace(10, 6, cls);  // {"class":"TRACKS" -> the class asked for
    size_t n = 0;
    for (auto _ : state) {
        sink.publish_line(line);
        ++n;
        while (sub.total() < n) std::this_thread::yield();
    }
}
void BM_round_trip_tracks_qos0(benchmark::State& s) { round_trip(s, "TRACKS"); }
void BM_round_trip_counts_qos1(benchmark::State& s) { round_trip(s, "COUNTS"); }
BENCHMARK(BM_round_trip_tracks_qos0)->Iterations(300)->UseRealTime();
BENCHMARK(BM_round_trip_counts_qos1)->Iterations(300)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
