// `persontrack fuse`: the TRACKS streams of several daemons (MQTT topics, TCP streams or files)
// fused into one site stream with global ids (docs/fusion.md).
#include <atomic>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>

#include "commands.h"
#include "input_error.h"
#include "number_checks.h"
#include "persontrack/exit_codes.h"
#include "persontrack/fusion/fuse_runner.h"
#include "persontrack/zones/zones.h"

namespace persontrack::cli {
namespace {

struct FuseCliOptions {
    std::string mqtt, filter = "persontrack/+", publish = "persontrack/site", out = "-";
    std::string username, password_file, client_id = "persontrack-fuse", zones;
    std::vector<std::string> tcp, files, poses;
    bool no_publish = false;
    double duration = 0, counts_interval = 60;
    fusion::FuseParams params;
};

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

// "SERIAL=X,Y,Z[,YAW[,PITCH,ROLL]]"
void parse_pose(const std::string& text, std::map<std::string, zones::SitePose>& poses) {
    const size_t eq = text.find('=');
    std::vector<double> v;
    try {
        size_t at = eq + 1;
        while (eq != std::string::npos && at <= text.size()) {
            size_t used = 0;
            v.push_back(std::stod(text.substr(at), &used));
            at += used + 1;
        }
    } catch (const std::exception&) {
        v.clear();
    }
    if (eq == std::string::npos || eq == 0 || (v.size() != 3 && v.size() != 4 && v.size() != 6))
        throw CliError(Problem::BadArgument, "--pose " + text,
                       "expected SERIAL=X,Y,Z[,YAW[,PITCH,ROLL]]");
    zones::SitePose p{v[0], v[1], v[2], 0, 0, 0};
    if (v.size() > 3) p.yaw_deg = v[3];
    if (v.size() > 4) p.pitch_deg = v[4], p.roll_deg = v[5];
    poses[text.substr(0, eq)] = p;
}

std::string first_line(const std::string& path) {
    require_file(path);
    std::ifstream f(path);
    std::string line;
    std::getline(f, line);
    return line;
}

fusion::FuseRunOptions run_options(const FuseCliOptions& o, bool mqtt) {
    fusion::FuseRunOptions r;
    r.params = o.params;
    r.release = PERSONTRACK_VERSION;
    r.out = o.out == "none" ? "" : o.out;
    r.zones_file = o.zones;
    r.counts_interval_s = o.counts_interval;
    for (const auto& p : o.poses) parse_pose(p, r.poses);
    if (mqtt && !o.no_publish) {
        output::MqttSinkOptions m;
        if (!output::parse_mqtt_url(o.mqtt, m.broker))
            throw CliError(Problem::BadArgument, "--mqtt " + o.mqtt, "expected mqtt://HOST[:PORT]");
        m.client_id = o.client_id + "-out";
        m.topic_prefix = o.publish;
        m.username = o.username;
        if (!o.password_file.empty()) m.password = first_line(o.password_file);
        r.publish = m;
    }
    if (!o.zones.empty()) require_file(o.zones);
    return r;
}

std::vector<std::pair<std::string, std::string>> file_inputs(const FuseCliOptions& o) {
    std::vector<std::pair<std::string, std::string>> files;
    for (const auto& f : o.files) {
        const size_t eq = f.find('=');
        if (eq == std::string::npos || eq == 0)
            throw CliError(Problem::BadArgument, "--file " + f, "expected SERIAL=PATH");
        require_file(f.substr(eq + 1));
        files.push_back({f.substr(0, eq), f.substr(eq + 1)});
    }
    return files;
}

int run_live(const FuseCliOptions& o, fusion::FuseRunner& runner, bool mqtt) {
    fusion::LineQueue q;
    std::unique_ptr<fusion::MqttInput> in_mqtt;
    if (mqtt) {
        fusion::MqttInputOptions m;
        output::MqttUrl url;
        output::parse_mqtt_url(o.mqtt, url);
        m.host = url.host, m.port = url.port, m.filter = o.filter;
        m.ignore_prefix = o.no_publish ? "" : o.publish;
        m.client_id = o.client_id + "-in";
        m.username = o.username;
        if (!o.password_file.empty()) m.password = first_line(o.password_file);
        in_mqtt = std::make_unique<fusion::MqttInput>(m, q);
    }
    std::vector<std::unique_ptr<fusion::TcpInput>> in_tcp;
    for (const auto& t : o.tcp) {
        try {
            in_tcp.push_back(std::make_unique<fusion::TcpInput>(t, q));
        } catch (const std::invalid_argument& e) {
            throw CliError(Problem::BadArgument, "--tcp", e.what());
        }
    }
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
    return fusion::run_fuse_live(runner, q, g_stop, o.duration);
}

int run_fuse(const FuseCliOptions& o) {
    try {
        if (!o.files.empty() && (!o.tcp.empty() || !o.mqtt.empty()))
            throw CliError(Problem::BadArgument, "--file",
                           "recorded files go without --tcp/--mqtt");
        const bool mqtt = o.files.empty() && (!o.mqtt.empty() || o.tcp.empty());
        FuseCliOptions opt = o;
        if (mqtt && opt.mqtt.empty()) opt.mqtt = "mqtt://127.0.0.1:1883";
        output::MqttUrl url;
        if (mqtt && !output::parse_mqtt_url(opt.mqtt, url))
            throw CliError(Problem::BadArgument, "--mqtt " + opt.mqtt,
                           "expected mqtt://HOST[:PORT]");
        const auto files = file_inputs(opt);
        std::unique_ptr<fusion::FuseRunner> made;
        try {
            made = std::make_unique<fusion::FuseRunner>(run_options(opt, mqtt));
        } catch (const zones::ZoneFileError& e) {
            throw CliError(Problem::BadInput, opt.zones, e.what());
        } catch (const std::runtime_error& e) {
            if (dynamic_cast<const CliError*>(&e)) throw;
            throw CliError(Problem::CannotCreate, opt.out, e.what());
        }
        fusion::FuseRunner& runner = *made;
        if (!files.empty()) return fusion::run_fuse_files(runner, files);
        return run_live(opt, runner, mqtt);
    } catch (const std::exception&) {
        return report_current("fuse", std::current_exception(), o.out);
    }
}

void add_params(CLI::App* cmd, fusion::FuseParams& p) {
    cmd->add_option("--gate", p.gate_m, "A sensor's new track joins a fused track this close, m")
        ->default_val(p.gate_m)
        ->check(kPositive);
    cmd->add_option("--gate-speed", p.gate_speed, "... whose velocity differs by at most m/s")
        ->default_val(p.gate_speed)
        ->check(kPositive);
    cmd->add_option("--coast", p.coast_s, "A fused track no sensor sees is kept this long, s")
        ->default_val(p.coast_s)
        ->check(kNonNegative);
    cmd->add_option("--silence", p.silence_s, "A sensor silent this long is gone, s")
        ->default_val(p.silence_s)
        ->check(kPositive);
    cmd->add_option("--cycle-wait", p.cycle_wait_s,
                    "A cycle waits at most this for the slowest live sensor, s")
        ->default_val(p.cycle_wait_s)
        ->check(kPositive);
}

}  // namespace

void add_fuse(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<FuseCliOptions>();
    auto* cmd = app.add_subcommand(
        "fuse", "Fuse the TRACKS streams of several daemons into site tracks with global ids");
    cmd->add_option("--mqtt", o->mqtt,
                    "Broker of the daemons' topics (default, mqtt://127.0.0.1:1883)");
    cmd->add_option("--sensors", o->filter, "Topic filter of the daemons' prefixes")
        ->default_val(o->filter);
    cmd->add_option("--tcp", o->tcp, "A daemon's TCP stream HOST:PORT (repeat; instead of MQTT)");
    cmd->add_option("--file", o->files,
                    "A recorded stream SERIAL=PATH (repeat): fuse offline, by the lines' time");
    cmd->add_option("--pose", o->poses,
                    "SERIAL=X,Y,Z[,YAW[,PITCH,ROLL]]: the pose of a sensor whose stream is in its "
                    "sensor frame (repeat)");
    cmd->add_option("--out", o->out,
                    "The fused stream as JSON lines ('-': stdout, 'none': nowhere)")
        ->default_str("-");
    cmd->add_option("--publish", o->publish,
                    "With MQTT: publish the fused stream under this prefix")
        ->default_val(o->publish);
    cmd->add_flag("--no-publish", o->no_publish, "With MQTT: do not publish the fused stream");
    cmd->add_option("--username", o->username, "Broker user name");
    cmd->add_option("--password-file", o->password_file, "Broker password (first line)");
    cmd->add_option("--client-id", o->client_id, "Broker client id stem")
        ->default_val(o->client_id);
    cmd->add_option("--zones", o->zones, "Zones file: ZONE and COUNTS lines on the fused tracks");
    cmd->add_option("--counts-interval", o->counts_interval, "Seconds between COUNTS lines")
        ->default_val(60)
        ->check(kPositive);
    cmd->add_option("--duration", o->duration, "Stop after this many seconds (0: on SIGTERM)")
        ->default_val(0)
        ->check(kNonNegative);
    add_params(cmd, o->params);
    cmd->callback([o, &exit_code] { exit_code = run_fuse(*o); });
}

}  // namespace persontrack::cli
