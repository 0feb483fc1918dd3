// Every persontrack subcommand that reads a capture, run as a user runs it, on each kind of bad
// input: the same exit code and the same one-line text for the same case in every tool
// (src/apps/cli/input_error.h has the table; docs/cli.md lists it).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "persontrack/exit_codes.h"
#include "persontrack/sim/scenario.h"
#include "persontrack/sim/simulator.h"
#include "support/paths.h"

namespace fs = std::filesystem;
using namespace persontrack;

namespace {

struct Run {
    int rc = -1;
    std::string out, err;
};

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

const fs::path& dir() {
    static const fs::path d = pt_test::scratch_dir("cli-errors");
    return d;
}

Run run(const std::string& args) {
    const fs::path out = dir() / "stdout.txt", err = dir() / "stderr.txt";
    const int st = std::system((pt_test::persontrack_bin() + " " + args + " >" + out.string() +
                                " 2>" + err.string() + " </dev/null")
                                   .c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(out), slurp(err)};
}

// demo-512x10 simulated at a lidar mode and profile: X.pcap and X.json, made once.
std::string capture(const std::string& mode, const std::string& profile, int frames) {
    const std::string stem =
        (dir() / ("demo-" + mode + "-" + profile + "-" + std::to_string(frames))).string();
    if (fs::exists(stem + ".pcap")) return stem;
    auto spec = sim::load_scenario(
        (pt_test::source_dir() / "tools" / "scenarios" / "demo-512x10.yaml").string());
    spec.sensor.lidar_mode = mode;
    spec.sensor.profile = profile;
    sim::Simulator s(spec, 1);
    sim::write_simulation(s, stem + ".pcap", stem + ".truth.jsonl", stem + ".json", frames);
    return stem;
}

// The inputs of every case, made once per test process.
struct Inputs {
    std::string pcap, meta, truncated, orphan, junk, bad_meta;
    std::string meta_1024, meta_rng19;  // same packet size, other width; other profile
    std::string pcap_1024, meta_512_for_1024;
};

const Inputs& inputs() {
    static Inputs in;
    if (!in.pcap.empty()) return in;
    const std::string base = capture("512x10", "LEGACY", 12);
    in.pcap = base + ".pcap";
    in.meta = base + ".json";
    in.meta_1024 = capture("1024x10", "LEGACY", 1) + ".json";
    in.meta_rng19 = capture("512x10", "RNG19_RFL8_SIG16_NIR16", 1) + ".json";
    in.pcap_1024 = capture("1024x10", "LEGACY", 6) + ".pcap";
    in.meta_512_for_1024 = in.meta;
    // Cut 1000 bytes into the last records: the capture ends inside a packet.
    in.truncated = (dir() / "cut.pcap").string();
    fs::copy_file(in.pcap, in.truncated, fs::copy_options::overwrite_existing);
    fs::resize_file(in.truncated, fs::file_size(in.pcap) - 1000);
    in.orphan = (dir() / "orphan.pcap").string();  // no orphan.json beside it
    fs::copy_file(in.pcap, in.orphan, fs::copy_options::overwrite_existing);
    in.junk = (dir() / "junk.pcap").string();
    std::ofstream(in.junk) << "this is not a capture at all, just text\n";
    in.bad_meta = (dir() / "bad.json").string();
    std::ofstream(in.bad_meta) << "{\"lidar_mode\": ";
    return in;
}

// The capture-reading subcommands, with {P} the capture and {M} " --meta M" (or nothing).
struct Tool {
    const char* name;  // as it says it: "persontrack NAME: ..."
    std::string args;
};

std::vector<Tool> tools() {
    const std::string d = dir().string();
    return {{"info", "info {P}{M}"},
            {"digest", "digest {P}{M}"},
            {"dump", "dump {P}{M} --out " + d + "/d.csv"},
            {"replay", "replay {P}{M} -q --out " + d + "/r.jsonl"},
            {"render", "render {P}{M} --out " + d + "/r.png"},
            {"render", "render --labels {P}{M} --out " + d + "/l.png"},
            {"bench", "bench {P}{M} --frames 4"},
            {"scan-stats", "scan-stats {P}{M}"}};
}

std::string command_for(std::string args, const std::string& pcap, const std::string& meta) {
    args.replace(args.find("{P}"), 3, pcap);
    args.replace(args.find("{M}"), 3, meta.empty() ? "" : " --meta " + meta);
    return args;
}

// The text after "persontrack TOOL: " of the one error line on stderr ("" if not exactly one).
std::string one_line(const Run& r, const std::string& tool) {
    const std::string lead = "persontrack " + tool + ": ";
    std::istringstream in(r.err);
    std::string line, found;
    int n = 0;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        ++n;
        if (line.rfind(lead, 0) == 0) found = line.substr(lead.size());
    }
    return n == 1 ? found : std::string();
}

struct Case {
    const char* what;
    std::string pcap, meta;
    int rc;
    std::string says;  // in the one line
};

}  // namespace

TEST_CASE("every capture tool gives the same exit code and text for the same bad input",
          "[cli][errors]") {
    // Proves issue 20 item 7 (and item 1): for each case every tool exits with the one code
    // of the table, says it in exactly one line, and the line is the same text in every tool.
    const Inputs& in = inputs();
    const std::string absent = (dir() / "absent.pcap").string();
    const std::string absent_meta = (dir() / "absent.json").string();
    const std::vector<Case> cases = {
        {"missing capture", absent, in.meta, kExitNoInput, absent + ": no such file"},
        {"missing --meta", in.pcap, absent_meta, kExitNoInput, absent_meta + ": no such file"},
        {"malformed metadata", in.pcap, in.bad_meta, kExitDataErr, in.bad_meta},
        {"not a capture", in.junk, in.meta, kExitDataErr, in.junk + ": not a readable pcap file"},
        {"metadata of another profile", in.pcap, in.meta_rng19, kExitDataErr,
         "does udp_profile_lidar match the capture?"},
        {"metadata of a wider mode, same packet size", in.pcap, in.meta_1024, kExitDataErr,
         in.pcap + ": lidar mode mismatch: the sensor runs a narrower mode"},
        {"metadata of a narrower mode, same packet size", in.pcap_1024, in.meta_512_for_1024,
         kExitDataErr, in.pcap_1024 + ": lidar mode mismatch: the sensor runs a wider mode"},
    };
    for (const Case& c : cases) {
        std::set<std::string> texts;
        for (const Tool& t : tools()) {
            const std::string args = command_for(t.args, c.pcap, c.meta);
            const Run r = run(args);
            INFO(c.what << ": persontrack " << args << "\n" << r.err);
            CHECK(r.rc == c.rc);
            const std::string line = one_line(r, t.name);
            CHECK_THAT(line, Catch::Contains(c.says));
            texts.insert(line);
        }
        INFO(c.what);
        CHECK(texts.size() == 1u);  // one text per case
    }
}

TEST_CASE("the tools that need metadata say how to give it, and info works without",
          "[cli][errors]") {
    const Inputs& in = inputs();
    for (const Tool& t : tools()) {
        const Run r = run(command_for(t.args, in.orphan, ""));
        INFO(t.args << "\n" << r.err);
        if (std::string(t.name) == "info") {
            CHECK(r.rc == kExitOk);
            CHECK_THAT(r.out, Catch::Contains("metadata: none"));
            continue;
        }
        CHECK(r.rc == kExitNoInput);
        CHECK(one_line(r, t.name) ==
              in.orphan + ": no metadata: give --meta M.json or put X.json beside X.pcap");
    }
}

TEST_CASE("a frame the capture does not hold is a usage error in every tool", "[cli][errors]") {
    const Inputs& in = inputs();
    const std::string d = dir().string();
    for (const std::string& args :
         {"dump " + in.pcap + " --frame 5000",
          "render " + in.pcap + " --frame 5000 --out " + d + "/f.png",
          "render --labels " + in.pcap + " --frame 5000 --out " + d + "/f.png"}) {
        const Run r = run(args);
        INFO(args << "\n" << r.err);
        CHECK(r.rc == kExitUsage);
        CHECK_THAT(r.err, Catch::Contains(in.pcap + ": no frame_id 5000"));
    }
}

TEST_CASE("an output that cannot be written is exit 73 in every tool", "[cli][errors]") {
    const Inputs& in = inputs();
    const std::string bad = "/nonexistent/dir/x";
    for (const std::string& args :
         {"dump " + in.pcap + " --out " + bad, "replay " + in.pcap + " -q --out " + bad,
          "render " + in.pcap + " --out " + bad, "render --labels " + in.pcap + " --out " + bad}) {
        const Run r = run(args);
        INFO(args << "\n" << r.err);
        CHECK(r.rc == kExitCantCreat);
        CHECK_THAT(r.err, Catch::Contains(bad));
    }
}

TEST_CASE("a truncated capture is used up to the cut and said once, with the byte offset",
          "[cli][errors]") {
    // Proves issue 20 item 8 (replay was silent): every tool that reads to the end warns with
    // where the capture is cut and how many scans came before it, and exits 0 because those
    // scans were used (dump and render stop at their scan and never meet the cut).
    const Inputs& in = inputs();
    const std::string cut_at = std::to_string(fs::file_size(in.truncated));
    for (const Tool& t : tools()) {
        const std::string name = t.name;
        if (name == "dump" || name == "render") continue;
        const std::string args = command_for(t.args, in.truncated, in.meta);
        const Run r = run(args);
        INFO(args << "\n" << r.err);
        CHECK(r.rc == kExitOk);
        const std::string line = one_line(r, t.name);
        CHECK_THAT(line, Catch::StartsWith("warning: " + in.truncated + ": truncated at byte "));
        CHECK_THAT(line, Catch::Contains("scans came out before the cut"));
        // The byte offset is where the whole records end, before the cut-off file end.
        const auto at = line.find("at byte ") + 8;
        const long offset = std::stol(line.substr(at));
        CHECK(offset < std::stol(cut_at));
        CHECK(offset > std::stol(cut_at) - 6600);  // within the one record that is cut
    }
}

TEST_CASE("sensor-replay: missing and malformed inputs as in the other tools", "[cli][errors]") {
    const Inputs& in = inputs();
    Run r = run("sensor-replay " + (dir() / "absent.pcap").string() + " --dest 127.0.0.1 -q");
    CHECK(r.rc == kExitNoInput);
    CHECK(one_line(r, "sensor-replay") == (dir() / "absent.pcap").string() + ": no such file");
    r = run("sensor-replay " + in.pcap + " --meta " + (dir() / "absent.json").string() +
            " --dest 127.0.0.1 -q");
    CHECK(r.rc == kExitNoInput);
    r = run("sensor-replay " + in.pcap + " --meta " + in.bad_meta + " --dest 127.0.0.1 -q");
    CHECK(r.rc == kExitDataErr);
    r = run("sensor-replay " + in.junk + " --meta " + in.meta + " --dest 127.0.0.1 -q");
    CHECK(r.rc == kExitDataErr);
    CHECK_THAT(one_line(r, "sensor-replay"), Catch::Contains(in.junk + ": not a readable pcap"));
}

TEST_CASE("out-of-range arguments are usage errors (64) before any input is read",
          "[cli][errors]") {
    // Proves issue 20 item 8: these ran (or failed later with another code) before.
    const Inputs& in = inputs();
    for (const std::string& args :
         {"info " + in.pcap + " --lidar-port 99999", "info " + in.pcap + " --imu-port 0",
          "digest " + in.pcap + " --lidar-port 70000", "dump " + in.pcap + " --frame -3",
          "dump " + in.pcap + " --frame 70000", "bench " + in.pcap + " --frames -1",
          "replay " + in.pcap + " --frames -1", "sensor-replay " + in.pcap + " --dest 127.0.0.1:x",
          "sensor-replay " + in.pcap + " --dest 127.0.0.1:99999",
          "sensor-replay " + in.pcap + " --dest [::1",
          "sensor-replay " + in.pcap + " --dest 127.0.0.1:7502 --lidar-port 7600"}) {
        const Run r = run(args);
        INFO(args << "\n" << r.err);
        CHECK(r.rc == kExitUsage);
        CHECK(!r.err.empty());
    }
}

TEST_CASE("a negative count or duration is refused with the rule, not CLI11's 1.8e308 bound",
          "[cli][errors]") {
    // Proves the sign checks say "must be 0 or more" in a short line: CLI11 2.1's own
    // NonNegativeNumber printed its upper bound as a 309-digit number.
    const Inputs& in = inputs();
    for (const std::string& args :
         {"bench " + in.pcap + " --frames -1", "replay " + in.pcap + " --frames -1",
          std::string("sim x.yaml --frames -2"), std::string("eval --min-points -1")}) {
        const Run r = run(args);
        INFO(args << "\n" << r.err);
        CHECK(r.rc == kExitUsage);
        CHECK_THAT(r.err, Catch::Contains("must be 0 or more"));
        CHECK(r.err.find("179769") == std::string::npos);
        CHECK(r.err.size() < 200);
    }
    const Run gate = run("eval --gate 0");
    INFO(gate.err);
    CHECK(gate.rc == kExitUsage);
    CHECK_THAT(gate.err, Catch::Contains("--gate: Value 0 must be more than 0"));
}

namespace {

// A UDP socket on a free loopback port (IPv4 or IPv6) counting what arrives.
struct Listener {
    int fd = -1;
    int port = 0;
    explicit Listener(bool v6) {
        fd = ::socket(v6 ? AF_INET6 : AF_INET, SOCK_DGRAM, 0);
        sockaddr_storage ss{};
        socklen_t len = 0;
        if (v6) {
            auto* a = reinterpret_cast<sockaddr_in6*>(&ss);
            a->sin6_family = AF_INET6;
            a->sin6_addr = in6addr_loopback;
            len = sizeof *a;
        } else {
            auto* a = reinterpret_cast<sockaddr_in*>(&ss);
            a->sin_family = AF_INET;
            a->sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            len = sizeof *a;
        }
        if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&ss), len) != 0) return;
        int buf = 8 << 20;
        ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
        ::getsockname(fd, reinterpret_cast<sockaddr*>(&ss), &len);
        port = ntohs(v6 ? reinterpret_cast<sockaddr_in6*>(&ss)->sin6_port
                        : reinterpret_cast<sockaddr_in*>(&ss)->sin_port);
    }
    ~Listener() {
        if (fd >= 0) ::close(fd);
    }
    // Counts datagrams on a thread while `send` runs, so none is lost to a full buffer.
    int count_during(const std::function<void()>& send) const {
        std::atomic<bool> done{false};
        std::atomic<int> n{0};
        timeval tv{0, 200000};
        ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
        std::thread reader([&] {
            char buf[65536];
            for (;;) {
                if (::recv(fd, buf, sizeof buf, 0) > 0)
                    ++n;
                else if (done)
                    return;
            }
        });
        send();
        done = true;
        reader.join();
        return n;
    }
};

}  // namespace

TEST_CASE("sensor-replay --dest takes HOST:PORT and [IPv6]:PORT", "[cli][errors]") {
    // Proves issue 20 item 8: "127.0.0.1:7502" was resolved as a host name and failed; now the
    // lidar packets arrive at that port (the IMU port stays --imu-port).
    const Inputs& in = inputs();
    for (const bool v6 : {false, true}) {
        Listener l(v6);
        if (l.port == 0) {
            WARN("no " << (v6 ? "IPv6" : "IPv4") << " loopback here: not checked");
            continue;
        }
        const std::string dest =
            v6 ? "[::1]:" + std::to_string(l.port) : "127.0.0.1:" + std::to_string(l.port);
        Run r;
        const int got = l.count_during(
            [&] { r = run("sensor-replay " + in.pcap + " --dest " + dest + " --rate 4 -q"); });
        INFO(dest << "\n" << r.err);
        CHECK(r.rc == kExitOk);
        CHECK(got == 12 * 32);  // 12 scans of 32 lidar packets (512x10, 16 columns each)
    }
}

TEST_CASE("a missing scenario is exit 66 in every tool that simulates", "[cli][errors]") {
    // sim and render --labels said 65 (the scenario loader's "file:" error) for a file that is
    // not there; bench said 66. One case, one code.
    const std::string absent = (dir() / "absent.yaml").string(), out = (dir() / "s.png").string();
    for (const std::string& args :
         {"sim " + absent + " --out " + (dir() / "s.pcap").string(),
          "render " + absent + " --out " + out, "render --labels " + absent + " --out " + out,
          "bench " + absent}) {
        const Run r = run(args);
        INFO(args << "\n" << r.err);
        CHECK(r.rc == kExitNoInput);
        CHECK_THAT(r.err, Catch::Contains(absent + ": no such file"));
    }
}
