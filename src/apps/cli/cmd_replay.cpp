// `persontrack replay`: a capture through the pipeline offline, writing the daemon's TRACKS lines.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "capture_input.h"
#include "commands.h"
#include "input_error.h"
#include "number_checks.h"
#include "persontrack/daemon/config.h"
#include "persontrack/daemon/offline_replay.h"
#include "persontrack/exit_codes.h"

namespace persontrack::cli {
namespace {

struct ReplayCliOptions {
    std::string pcap, meta, out = "-", rate = "max", preset, config, objects;
    std::vector<std::string> sets;
    bool virtual_clock = false, zero_latency = false, quiet = false;
    int64_t frames = -1;
    int lidar_port = 0;
};

// "max" or a positive number; false otherwise.
bool parse_rate(const std::string& text, double& rate) {
    if (text == "max") {
        rate = 0;
        return true;
    }
    try {
        size_t used = 0;
        rate = std::stod(text, &used);
        return used == text.size() && rate > 0;
    } catch (const std::exception&) {
        return false;
    }
}

// One line per frame with every segmented object, its votes and label: why a person was or
// was not found.
std::string objects_line(const perception::FrameResult& r) {
    nlohmann::json objects = nlohmann::json::array();
    for (const auto& o : r.debug.objects) {
        const auto& v = o.votes;
        objects.push_back({{"x", o.x},
                           {"y", o.y},
                           {"z", o.z},
                           {"width", o.width},
                           {"length", o.length},
                           {"height", o.height},
                           {"points", o.points},
                           {"voxels", o.voxels.size()},
                           {"shape", v.shape},
                           {"normals", v.normals},
                           {"shadow", v.shadow},
                           {"normal_share", v.normal_share},
                           {"plane_rms", v.plane_rms},
                           {"person", o.person},
                           {"track", o.track_id}});
    }
    return nlohmann::json{{"class", "OBJECTS"}, {"frame_id", r.frame_id}, {"objects", objects}}
        .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The pipeline settings through the daemon's own config rules, so both runs mean the same keys.
void apply_config(const ReplayCliOptions& c, daemon::ReplayOptions& o) {
    std::vector<daemon::Override> overrides;
    if (!c.preset.empty()) overrides.push_back({"pipeline.preset", c.preset});
    for (const auto& s : c.sets) {
        daemon::Override ov = daemon::parse_override(s);
        if (ov.key.rfind("pipeline.", 0) != 0)
            throw CliError(Problem::BadArgument, "--set " + s,
                           "only pipeline.* keys apply to a replay");
        overrides.push_back(ov);
    }
    const daemon::DaemonConfig cfg = daemon::load_config(c.config, overrides);
    o.params = cfg.pipeline;
    o.frame_period_from_sensor = !cfg.frame_period_set;
}

daemon::ReplayOptions replay_options(const ReplayCliOptions& c) {
    daemon::ReplayOptions o;
    o.pcap_path = c.pcap;
    o.meta_path = c.meta;
    o.virtual_clock = c.virtual_clock;
    o.zero_latency = c.zero_latency;
    o.max_frames = c.frames;
    o.lidar_port = c.lidar_port;
    if (!parse_rate(c.rate, o.rate))
        throw CliError(Problem::BadArgument, "--rate " + c.rate, "expected a number > 0 or max");
    apply_config(c, o);
    return o;
}

// An output file opened for writing, or stdout for "-".
std::ostream& open_out(const std::string& path, std::ofstream& file) {
    if (path == "-") return std::cout;
    file.open(path, std::ios::binary | std::ios::trunc);
    if (!file) throw CliError(Problem::CannotCreate, path);
    return file;
}

void print_summary(const daemon::ReplayStats& s) {
    std::fprintf(
        stderr,
        "replay: %llu scans, %llu processed, %llu skipped; processing median "
        "%.2f ms, max %.2f ms; %llu lidar packets (%llu dropped), %llu lost "
        "columns\n",
        (unsigned long long)s.scans, (unsigned long long)s.processed, (unsigned long long)s.skipped,
        s.processing_ms_median, s.processing_ms_max, (unsigned long long)s.lidar_packets,
        (unsigned long long)(s.batcher.wrong_size + s.batcher.bad_crc + s.batcher.late_packets),
        (unsigned long long)s.batcher.lost_columns);
}

// The capture through the pipeline into `out` (and the objects file); the stream is judged
// like every other tool's decoding afterwards.
void replay(const ReplayCliOptions& c, const daemon::ReplayOptions& o, const CaptureInput& in,
            std::ostream& out, std::ofstream& objects) {
    double last_report = 0;
    auto progress = [&](const daemon::ReplayStats& s) {
        if (c.quiet || s.wall_s - last_report < 2.0) return;
        last_report = s.wall_s;
        std::fprintf(stderr, "replay: %llu frames, %llu skipped, %.1f s of capture in %.1f s\n",
                     (unsigned long long)s.processed, (unsigned long long)s.skipped, s.capture_s,
                     s.wall_s);
    };
    auto sink = [&](const perception::FrameResult& r, const std::string& line) {
        out << line << '\n';
        if (objects.is_open()) objects << objects_line(r) << '\n';
    };
    const daemon::ReplayStats s = daemon::run_offline_replay(o, sink, progress);
    out.flush();
    if (!out) throw CliError(Problem::WriteFailed, c.out);
    if (!c.quiet) print_summary(s);
    io::CaptureStats st;
    st.pcap = s.pcap;
    st.batcher = s.batcher;
    st.lidar_datagrams = s.lidar_packets;
    st.scans = s.scans;
    judge_decoding("replay", in, st);
}

int run_replay(const ReplayCliOptions& c) {
    try {
        daemon::ReplayOptions o = replay_options(c);
        const CaptureInput in = open_capture(c.pcap, c.meta, c.lidar_port > 0 ? c.lidar_port : -1);
        o.meta_path = in.meta;
        std::ofstream objects_file, file;
        if (!c.objects.empty()) {
            o.params.debug = true;
            open_out(c.objects, objects_file);
        }
        std::ostream& out = open_out(c.out, file);
        replay(c, o, in, out, objects_file);
        return kExitOk;
    } catch (const std::exception&) {
        return report_current("replay", std::current_exception(), c.pcap);
    }
}

}  // namespace

void add_replay(CLI::App& app, int& exit_code) {
    auto c = std::make_shared<ReplayCliOptions>();
    auto* cmd = app.add_subcommand(
        "replay", "Run the pipeline on a capture offline, writing the daemon's TRACKS lines");
    cmd->add_option("pcap", c->pcap, "Capture (.pcap)")->required();
    cmd->add_option("--meta", c->meta, "Sensor metadata JSON (default: X.json beside X.pcap)");
    cmd->add_option("--rate", c->rate,
                    "max: every frame at full speed; R: R x real time, skipping frames the "
                    "pipeline cannot finish in time")
        ->default_str("max");
    cmd->add_option("--out", c->out, "TRACKS lines to this file ('-': stdout)")->default_str("-");
    cmd->add_option("--preset", c->preset, "Pipeline preset: default or paper");
    cmd->add_option("--set", c->sets,
                    "Override one pipeline key: pipeline.key=value (persontrackd --settings lists "
                    "them)");
    cmd->add_option("--config", c->config, "Take the pipeline section of this daemon config");
    cmd->add_flag("--virtual-clock", c->virtual_clock,
                  "With --rate: skip frames as in real time, without waiting");
    cmd->add_flag("--zero-latency", c->zero_latency,
                  "Write latency_ms 0 so repeated runs are byte-identical");
    cmd->add_option("--frames", c->frames, "Stop after N scans")->check(kNonNegative);
    cmd->add_option("--lidar-port", c->lidar_port, "Lidar UDP port (default: the metadata's)")
        ->check(CLI::Range(1, 65535));
    cmd->add_option("--objects", c->objects,
                    "Also write every frame's segmented objects with their votes and label "
                    "(JSON lines) to this file");
    cmd->add_flag("--quiet,-q", c->quiet, "No progress or summary on stderr");
    cmd->callback([c, &exit_code] { exit_code = run_replay(*c); });
}

}  // namespace persontrack::cli
