// `persontrack sim` of a scenario with `sensors:`: one capture, metadata and sensor-frame truth
// per sensor (named with the serial) and one truth file in the site (= room) frame.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "persontrack/io/pcap_writer.h"
#include "persontrack/sim/sensor_model.h"
#include "persontrack/sim/simulator.h"
#include "persontrack/zones/site.h"

namespace persontrack::sim {
namespace {

zones::SitePose pose_of(const SensorSpec& s) {
    return {s.position[0], s.position[1], s.height, s.yaw_deg, s.pitch_deg, s.roll_deg};
}

std::ofstream open_out(const std::string& path) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot be written");
    return f;
}

struct SensorRun {
    std::unique_ptr<Simulator> sim;
    std::unique_ptr<io::PcapWriter> pcap;
    std::ofstream truth;
    zones::SitePose pose;
    std::string serial;
    SimFrame frame;
};

// Every sensor's host (pcap) clock is the same; their sensor clocks differ by time_start and
// clock_offset, as real sensors' internal oscillators do.
SimOptions options_of(const Scenario& sc, size_t i, uint64_t seed) {
    SimOptions o;
    o.seed = seed + i;
    o.src_ip = 0x7f000002u + uint32_t(i);
    const auto start = [](const SensorSpec& s) {
        return int64_t(std::llround((s.time_start_s + s.clock_offset_s) * 1e9));
    };
    o.host_epoch_ns =
        uint64_t(int64_t(o.host_epoch_ns) + start(sc.sensors[0]) - start(sc.sensors[i]));
    return o;
}

void object_to_site(const zones::SitePose& p, ObjectTruth& o) {
    const zones::Vec3 v = zones::to_site(p, {o.x, o.y, o.z});
    o.x = v.x, o.y = v.y, o.z = v.z;
    o.heading = std::remainder(o.heading + p.yaw_deg * M_PI / 180.0, 2 * M_PI);
}

// Site truth of one frame: each person where the sensor with most returns on them saw them
// (rolling shutter: each sensor's sweep passes at its own moment), visible when any sensor sees
// them, with every sensor's returns and the sensors that see them.
FrameTruth site_truth(const std::vector<SensorRun>& runs, const Scenario& sc, int index) {
    FrameTruth t = runs[0].frame.truth;
    t.frame_id = uint16_t(index & 0xffff);
    t.sensor_time_ns = uint64_t(std::llround(sc.sensors[0].time_start_s * 1e9)) +
                       uint64_t(index) * uint64_t(1e9 / runs[0].sim->info().frames_per_second);
    std::string ids;
    for (const auto& r : runs)
        ids += std::string(ids.empty() ? "" : ",") + "{\"sn\":\"" + r.serial +
               "\",\"frame_id\":" + std::to_string(r.frame.truth.frame_id) + "}";
    t.site_keys = "\"frame\":\"site\",\"sensors\":[" + ids + "]";
    for (size_t k = 0; k < t.persons.size(); ++k) {
        ObjectTruth& p = t.persons[k];
        size_t best = 0;
        std::string points, seen;
        for (size_t i = 0; i < runs.size(); ++i) {
            const ObjectTruth& q = runs[i].frame.truth.persons[k];
            if (q.points > runs[best].frame.truth.persons[k].points) best = i;
            points += std::string(i ? "," : "") + std::to_string(q.points);
            if (q.visible)
                seen += std::string(seen.empty() ? "" : ",") + "\"" + runs[i].serial + "\"";
        }
        p = runs[best].frame.truth.persons[k];
        object_to_site(runs[best].pose, p);
        p.visible = !seen.empty();
        p.site_keys = "\"seen_by\":[" + seen + "],\"sensor_points\":[" + points + "]";
    }
    for (auto& m : t.movers) object_to_site(runs[0].pose, m);
    return t;
}

// A persontrackd config for the simulated sensor: its metadata and its pose in the site, so
// `persontrackd --config X.SN.site.yaml --replay X.SN.pcap` streams site-frame tracks.
void write_site_config(const std::string& path, const std::string& meta, const SensorSpec& s) {
    std::ofstream f = open_out(path);
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "# persontrackd config of simulated sensor %s (persontrack sim)\n"
                  "sensor:\n  metadata: \"%s\"\n"
                  "site:\n  x: %.3f\n  y: %.3f\n  z: %.3f\n  yaw_deg: %.3f\n"
                  "  pitch_deg: %.3f\n  roll_deg: %.3f\n",
                  s.prod_sn.c_str(), std::filesystem::absolute(meta).string().c_str(),
                  s.position[0], s.position[1], s.height, s.yaw_deg, s.pitch_deg, s.roll_deg);
    f << buf;
    if (!f.flush()) throw std::runtime_error(path + ": write failed");
}

}  // namespace

std::string sensor_file(const std::string& path, const std::string& serial) {
    const std::filesystem::path p(path);
    const std::string name = p.filename().string();
    const size_t dot = name.find('.', 1);
    const std::string named = dot == std::string::npos
                                  ? name + "." + serial
                                  : name.substr(0, dot) + "." + serial + name.substr(dot);
    return (p.parent_path() / named).string();
}

SiteWriteResult write_site_simulation(const Scenario& sc, uint64_t seed,
                                      const std::string& pcap_path, const std::string& truth_path,
                                      const std::string& meta_path, int frames) {
    SiteWriteResult res;
    std::vector<SensorRun> runs(sc.sensors.size());
    for (size_t i = 0; i < runs.size(); ++i) {
        Scenario one = sc;
        one.sensor = sc.sensors[i];
        one.sensors.clear();
        SensorRun& r = runs[i];
        r.serial = sc.sensors[i].prod_sn;
        r.pose = pose_of(sc.sensors[i]);
        r.sim = std::make_unique<Simulator>(std::move(one), options_of(sc, i, seed));
        res.pcaps.push_back(sensor_file(pcap_path, r.serial));
        const std::string meta =
            meta_path.empty() ? std::filesystem::path(pcap_path).replace_extension(".json").string()
                              : meta_path;
        res.metas.push_back(sensor_file(meta, r.serial));
        open_out(res.metas.back()) << metadata_json(r.sim->info());
        write_site_config(
            sensor_file(std::filesystem::path(pcap_path).replace_extension(".site.yaml").string(),
                        r.serial),
            res.metas.back(), sc.sensors[i]);
        r.pcap = std::make_unique<io::PcapWriter>(res.pcaps.back(), 1500);
        if (!truth_path.empty()) r.truth = open_out(sensor_file(truth_path, r.serial));
        res.per_sensor.emplace_back();
    }
    std::ofstream site;
    if (!truth_path.empty()) site = open_out(truth_path);
    const int count = runs[0].sim->frame_count();
    const int n = frames < 0 ? count : std::min(frames, count);
    for (int k = 0; k < n; ++k) {
        for (size_t i = 0; i < runs.size(); ++i) {
            SensorRun& r = runs[i];
            r.sim->frame(k, r.frame);
            for (const auto& d : r.sim->datagrams(r.frame)) {
                r.pcap->write(d);
                (d.payload.size() == 48 ? res.per_sensor[i].imu_packets
                                        : res.per_sensor[i].lidar_packets)++;
            }
            if (r.truth.is_open()) r.truth << truth_line(r.frame.truth) << '\n';
            res.per_sensor[i].frames++;
        }
        if (site.is_open()) site << truth_line(site_truth(runs, sc, k)) << '\n';
        res.frames++;
    }
    for (auto& r : runs) {
        r.pcap->close();
        if (r.truth.is_open() && !r.truth.flush()) throw std::runtime_error("truth: write failed");
    }
    if (site.is_open() && !site.flush()) throw std::runtime_error(truth_path + ": write failed");
    return res;
}

}  // namespace persontrack::sim
