// The simulator is at least as hard as the real sensor (issue 16): the scan statistics of
// eval/scan_stats.h on every real capture in ../shared/ouster-samples give a real spread per
// figure; the "ouster" sensor model simulating tests/scenarios/realism-hall.yaml through each
// capture's own beam table must land inside that spread, give or take the margin below. The
// "ideal" model must not (else the statistics could not tell a clean simulator from a real one).
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <sstream>

#include "persontrack/eval/scan_stats.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/sim/simulator.h"
#include "sim/sim_support.h"
#include "support/paths.h"

using namespace persontrack;

namespace {

struct RealCapture {
    const char* pcap;
    const char* meta;
    bool calibrated;  // FW >= 2.1: calibrated reflectivity and 16-bit near-IR
};

// Every capture that decodes (the FUSA profile does not; shot_limiting holds one packet).
const RealCapture kCaptures[] = {
    {"OS-1-32-G_v2.1.1_1024x10.pcap", "OS-1-32-G_v2.1.1_1024x10.json", true},
    {"OS-2-32-U0_v2.0.0_1024x10.pcap", "OS-2-32-U0_v2.0.0_1024x10.json", false},
    {"OS-0-32-U1_v2.2.0_1024x10.pcap", "OS-0-32-U1_v2.2.0_1024x10.json", true},
    {"OS-2-128-U1_v2.3.0_1024x10.pcap", "OS-2-128-U1_v2.3.0_1024x10.json", true},
    {"OS-0-128-U1_v2.3.0_1024x10.pcap", "OS-0-128-U1_v2.3.0_1024x10.json", true},
    {"fw1.14_lossy/OS-1-32-U0_v1.14_512x10_lossy.pcap",
     "fw1.14_lossy/OS-1-32-U0_v1.14_512x10_lossy.json", false},
    {"sdk-tests/OS-1-128_v2.3.0_1024x10_lb_n3.pcap", "sdk-tests/OS-1-128_v2.3.0_1024x10.json",
     true},
    {"sdk-tests/OS-1-64_1024x10_fw20.pcap", "sdk-tests/OS-1-64_sensor_config_reduced.json", false},
};

// Figures that depend on reflectivity or near-IR calibration: from calibrated captures only.
bool needs_calibration(const std::string& key) {
    return key.rfind("refl", 0) == 0 || key.rfind("retro", 0) == 0 || key.rfind("nir_p", 0) == 0 ||
           key == "small_holes_dark" || key == "dark_dropout" ||
           key.rfind("signal_per_refl", 0) == 0;
}

// Figures of the scene rather than the sensor (sky, what lies beyond 32 m, the nearest wall).
bool scene_figure(const std::string& key) {
    return key == "no_return" || key == "band_dropout_32_64" || key == "noise_mm_32_64" ||
           key == "min_range_m";
}

std::map<std::string, double> rows_of(const eval::ScanStats& s) {
    std::map<std::string, double> m;
    for (const auto& r : eval::stat_rows(s)) m[r.key] = r.value;
    return m;
}

eval::ScanStats real_stats(const std::string& pcap, const ouster::SensorInfo& info) {
    const ouster::XYZLut lut = ouster::make_xyz_lut(info);
    eval::ScanStatsAccumulator acc;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& s) {
        eval::accumulate(eval::make_scan_images(s, info, lut), acc);
        return acc.scans < 3;
    };
    io::decode_capture(pcap, info, cb);
    return eval::finish(acc);
}

// The hall through a capture's beam table (its lidar mode, the SIG16 profile for a signal).
eval::ScanStats sim_stats(const std::string& meta, const ouster::SensorInfo& real,
                          sim::SensorModel model) {
    sim::Scenario sc =
        sim::load_scenario((pt_test::source_dir() / "tests/scenarios/realism-hall.yaml").string());
    sc.sensor.metadata = meta;
    sc.sensor.lidar_mode = real.lidar_mode;
    sc.sensor.model = model;
    sim::Simulator simulator(std::move(sc), 3);
    const ouster::XYZLut lut = ouster::make_xyz_lut(simulator.info());
    eval::ScanStatsAccumulator acc;
    sim::SimFrame f;
    // Four frames of a 32-beam table, two of a wider one: enough depth steps and band pixels
    // for figures steady to a few tenths of a percent.
    const int frames = simulator.info().pixels_per_column <= 32 ? 4 : 2;
    for (int i = 0; i < frames; ++i) {
        simulator.frame(i * 3, f);
        eval::accumulate(eval::make_scan_images(f.scan, simulator.info(), lut), acc);
    }
    return eval::finish(acc);
}

struct Spread {
    double lo = INFINITY, hi = -INFINITY;
    // The stated margin: 30 % below the lowest real figure and above the highest.
    double low() const { return lo - 0.3 * std::fabs(lo); }
    double high() const { return hi + 0.3 * std::fabs(hi); }
    bool holds(double v) const { return v >= low() && v <= high(); }
};

}  // namespace

TEST_CASE("realism: the ouster sensor model lies inside the real captures' spread", "[realism]") {
    PT_REQUIRE_SAMPLES();
    std::map<std::string, Spread> spread;
    std::vector<std::pair<std::string, ouster::SensorInfo>> tables;
    for (const RealCapture& c : kCaptures) {
        const std::string pcap = (pt_test::samples_dir() / c.pcap).string();
        const std::string meta = (pt_test::samples_dir() / c.meta).string();
        const ouster::SensorInfo info = ouster::load_metadata(meta);
        for (const auto& [key, v] : rows_of(real_stats(pcap, info))) {
            if (std::isnan(v) || (needs_calibration(key) && !c.calibrated)) continue;
            spread[key].lo = std::min(spread[key].lo, v);
            spread[key].hi = std::max(spread[key].hi, v);
        }
        tables.emplace_back(meta, info);
    }
    int checked = 0;
    for (const auto& [meta, info] : tables) {
        const auto sim = rows_of(sim_stats(meta, info, sim::SensorModel::Ouster));
        for (const auto& [key, v] : sim) {
            // A figure the hall gives no data for through this table (NaN: too few planes in a
            // band, say) is not compared; the count below keeps that rare.
            if (scene_figure(key) || !spread.count(key) || std::isnan(v)) continue;
            const Spread& s = spread.at(key);
            INFO(meta << ": " << key << " = " << v << ", real " << s.lo << " .. " << s.hi
                      << " (with the margin " << s.low() << " .. " << s.high() << ")");
            CHECK(s.holds(v));
            ++checked;
        }
    }
    CHECK(checked > 8 * 25);  // every beam table, (nearly) every figure
}

TEST_CASE("realism: the ideal sensor model is told apart by the statistics", "[realism]") {
    PT_REQUIRE_SAMPLES();
    const std::string meta = (pt_test::samples_dir() / kCaptures[0].meta).string();
    const ouster::SensorInfo info = ouster::load_metadata(meta);
    const auto real =
        rows_of(real_stats((pt_test::samples_dir() / kCaptures[0].pcap).string(), info));
    const auto ideal = rows_of(sim_stats(meta, info, sim::SensorModel::Ideal));
    const auto ouster = rows_of(sim_stats(meta, info, sim::SensorModel::Ouster));
    // The clean model floats almost no pixel at depth steps, keeps no signal on lost pixels and
    // has no near-IR striping; the fitted model and the real OS-1-32-G do.
    CHECK(ideal.at("steps_floating") < 1.0);
    CHECK(ouster.at("steps_floating") > 2.0);
    CHECK(real.at("steps_floating") > 2.0);
    CHECK(ideal.at("no_return_with_signal") == 0.0);
    CHECK(ouster.at("no_return_with_signal") > 2.0);
    CHECK(ideal.at("nir_striping") < 0.1);
    CHECK(ouster.at("nir_striping") > 0.1);
    CHECK(real.at("nir_striping") > 0.1);
}

TEST_CASE("realism: the ouster model is deterministic per seed", "[realism]") {
    sim::Scenario sc =
        sim::load_scenario((pt_test::source_dir() / "tests/scenarios/realism-hall.yaml").string());
    sim::Simulator a(sc, 5), b(sc, 5), c(sc, 6);
    sim::SimFrame fa, fb, fc;
    a.frame(3, fa);
    b.frame(3, fb);
    c.frame(3, fc);
    CHECK(fa.scan.range == fb.scan.range);
    CHECK(fa.scan.signal == fb.scan.signal);
    CHECK(fa.scan.near_ir == fb.scan.near_ir);
    CHECK(fa.owner == fb.owner);
    CHECK(fa.scan.range != fc.scan.range);
}

TEST_CASE("realism: a safety vest's stripes give retro-reflective pixels on the person",
          "[realism]") {
    // One person 4 m ahead, with and without retro_tape stripes; the ouster model.
    const std::string yaml = pt_test::one_person_yaml(", model: ouster");
    auto striped = yaml;
    striped.replace(striped.find("heading: 180}"), 13, "heading: 180, stripes: retro_tape}");
    auto retro_on_person = [](const std::string& text) {
        sim::Simulator s(sim::parse_scenario(text), 1);
        sim::SimFrame f;
        s.frame(0, f);
        int n = 0;
        for (size_t i = 0; i < f.owner.size(); ++i)
            n += f.owner[i] == 1 && f.scan.reflectivity[i] > 100;
        return n;
    };
    CHECK(retro_on_person(yaml) == 0);
    CHECK(retro_on_person(striped) >= 2);
}
