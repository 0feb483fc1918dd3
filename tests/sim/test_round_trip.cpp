// Round trip: simulated frames encoded into packets and decoded by the project's own decoder
// (ScanBatcher, PcapReader, XYZ LUT) give back exactly the simulated scan and its hit points.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "persontrack/io/pcap_reader.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/destagger.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/scan_batcher.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/sim/packet_encoder.h"
#include "persontrack/sim/sensor_model.h"
#include "persontrack/sim/simulator.h"
#include "sim_support.h"

using namespace persontrack;

namespace {

// Decodes a frame's lidar datagrams with the decoder's ScanBatcher.
ouster::LidarScan decode(const sim::Simulator& s, const sim::SimFrame& f) {
    ouster::ScanBatcher batcher(s.info());
    ouster::LidarScan out;
    bool got = false;
    for (const auto& d : s.datagrams(f))
        if (d.dst_port == s.info().udp_port_lidar)
            got = batcher.add(d.payload.data(), d.payload.size(), out) || got;
    if (!got) REQUIRE(batcher.flush(out));
    return out;
}

void require_same_scan(const ouster::LidarScan& a, const ouster::LidarScan& b) {
    REQUIRE(a.w == b.w);
    REQUIRE(a.h == b.h);
    CHECK(a.frame_id == b.frame_id);
    CHECK(a.range == b.range);
    CHECK(a.signal == b.signal);
    CHECK(a.reflectivity == b.reflectivity);
    CHECK(a.near_ir == b.near_ir);
    CHECK(a.timestamp == b.timestamp);
    CHECK(a.measurement_id == b.measurement_id);
    CHECK(a.valid_columns == b.w);
}

}  // namespace

TEST_CASE("decoded packets equal the simulated scan, LEGACY and RNG19", "[sim][roundtrip]") {
    for (const char* profile : {"LEGACY", "RNG19_RFL8_SIG16_NIR16"}) {
        for (const char* mode : {"512x10", "1024x10", "2048x10"}) {
            INFO(profile << " " << mode);
            auto sc = sim::parse_scenario(pt_test::one_person_yaml(
                std::string(", profile: ") + profile + ", lidar_mode: " + mode));
            sim::Simulator s(sc, 3);
            sim::SimFrame f;
            s.frame(1, f);
            const auto dec = decode(s, f);
            require_same_scan(dec, f.scan);
            CHECK(dec.frame_id == 1);
            if (std::string(profile) != "LEGACY") CHECK(dec.init_id == s.info().init_id);
        }
    }
}

TEST_CASE("decoded points are the simulator's hits within the range noise", "[sim][roundtrip]") {
    auto sc = pt_test::scenario("baseline");
    sim::Simulator s(sc, 1);
    sim::SimFrame f;
    s.frame(20, f);
    const auto dec = decode(s, f);
    const auto lut = ouster::make_xyz_lut(s.info());
    std::vector<double> xyz;
    ouster::cartesian(dec, lut, xyz);
    double sum = 0, sum2 = 0, worst = 0;
    int n = 0, person = 0;
    for (size_t i = 0; i < dec.range.size(); ++i) {
        if (dec.range[i] == 0) continue;
        // The error along the beam: the decoded point minus the true hit.
        const double dx = xyz[3 * i] - f.hit_xyz[3 * i], dy = xyz[3 * i + 1] - f.hit_xyz[3 * i + 1],
                     dz = xyz[3 * i + 2] - f.hit_xyz[3 * i + 2];
        const double e = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double signed_e = (dx * lut.direction[3 * i] + dy * lut.direction[3 * i + 1] +
                                 dz * lut.direction[3 * i + 2]) *
                                1000.0;
        sum += signed_e;
        sum2 += signed_e * signed_e;
        worst = std::max(worst, e);
        ++n;
        person += f.owner[i] == 1;
    }
    REQUIRE(n > 20000);  // a closed office returns almost every beam
    const double mean = sum / n, rms = std::sqrt(sum2 / n);
    CHECK(std::abs(mean) < 0.001);               // unbiased
    CHECK(rms == Approx(0.011).margin(0.0015));  // sigma 1.1 cm (plus 0.5 mm rounding)
    CHECK(worst < 0.07);                         // nothing beyond ~6 sigma
    CHECK(person == f.truth.persons.at(0).points);
}

TEST_CASE("beams leave at the metadata's altitude angles and pixel shifts align columns",
          "[sim][roundtrip]") {
    auto sc = pt_test::scenario("baseline");
    sim::Simulator s(sc, 1);
    const auto& info = s.info();
    sim::SimFrame f;
    s.frame(0, f);
    const int w = info.columns_per_frame, h = info.pixels_per_column;
    const auto lut = ouster::make_xyz_lut(info);
    std::vector<double> xyz;
    ouster::cartesian(f.scan, lut, xyz);
    // Destaggered column c sits at a single azimuth for every row: compare each row's point
    // azimuth with the azimuth implied by its destaggered column.
    const auto rng = ouster::destaggered(f.scan.range, h, w, info.pixel_shift_by_row);
    std::vector<double> x(size_t(w) * h), y(size_t(w) * h), z(size_t(w) * h);
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
            const size_t si = size_t(r) * w + c;
            const size_t di = size_t(r) * w + size_t((c + info.pixel_shift_by_row[size_t(r)]) % w);
            x[di] = xyz[3 * si];
            y[di] = xyz[3 * si + 1];
            z[di] = xyz[3 * si + 2];
        }
    const double col_rad = 2 * M_PI / w;
    int checked = 0, aligned = 0;
    for (int c = 0; c < w; ++c) {
        double ref = NAN;
        for (int r = 0; r < h; ++r) {
            const size_t i = size_t(r) * w + c;
            if (rng[i] < 3000) continue;  // far points: the beam-origin offset is negligible
            const double az = std::atan2(y[i], x[i]);
            if (std::isnan(ref)) {
                ref = az;
                continue;
            }
            double d = std::remainder(az - ref, 2 * M_PI);
            ++checked;
            aligned += std::abs(d) < 0.6 * col_rad;
        }
    }
    REQUIRE(checked > 10000);
    CHECK(aligned > checked * 0.99);
    // Elevation of far points seen from the lidar origin matches beam_altitude_angles.
    for (int r = 0; r < h; ++r) {
        const size_t i = size_t(r) * w + 100;
        if (f.scan.range[i] < 3000) continue;
        const double zl = xyz[3 * i + 2] - info.lidar_to_sensor_transform(2, 3) / 1000.0;
        const double el = std::atan2(zl, std::hypot(xyz[3 * i], xyz[3 * i + 1])) * 180 / M_PI;
        CHECK(el == Approx(info.beam_altitude_angles[size_t(r)]).margin(0.15));
    }
}

TEST_CASE("sim metadata JSON reads back to the same sensor", "[sim][roundtrip]") {
    auto sc = sim::parse_scenario(
        pt_test::one_person_yaml(", lidar_mode: 2048x10, profile: RNG19_RFL8_SIG16_NIR16"));
    sim::Simulator s(sc, 1);
    const auto back = ouster::parse_metadata(sim::metadata_json(s.info()));
    const auto& a = s.info();
    CHECK(back.columns_per_frame == 2048);
    CHECK(back.frames_per_second == 10);
    CHECK(back.pixels_per_column == a.pixels_per_column);
    CHECK(back.udp_profile_lidar == ouster::LidarProfile::RNG19_RFL8_SIG16_NIR16);
    CHECK(back.pixel_shift_by_row == a.pixel_shift_by_row);
    CHECK(back.pixel_shift_by_row[8] == 48);  // 24 at 1024 columns: a fixed angle per beam
    CHECK(back.beam_altitude_angles == a.beam_altitude_angles);
    CHECK(back.beam_azimuth_angles == a.beam_azimuth_angles);
    CHECK(back.lidar_to_sensor_transform == a.lidar_to_sensor_transform);
    CHECK(back.lidar_origin_to_beam_origin_mm == a.lidar_origin_to_beam_origin_mm);
    CHECK(back.init_id == a.init_id);
}

TEST_CASE("the built-in beam table is the real OS-1-32-G one", "[sim][roundtrip]") {
    PT_REQUIRE_SAMPLES();
    const auto real =
        ouster::load_metadata((pt_test::samples_dir() / "OS-1-32-G_v2.1.1_1024x10.json").string());
    const auto ours = ouster::parse_metadata(sim::builtin_os1_32_metadata());
    CHECK(ours.beam_altitude_angles == real.beam_altitude_angles);
    CHECK(ours.beam_azimuth_angles == real.beam_azimuth_angles);
    CHECK(ours.pixel_shift_by_row == real.pixel_shift_by_row);
    CHECK(ours.lidar_to_sensor_transform == real.lidar_to_sensor_transform);
}

TEST_CASE("a scenario may name a real metadata file", "[sim][roundtrip]") {
    PT_REQUIRE_SAMPLES();
    const std::string meta = (pt_test::samples_dir() / "OS-2-128-U1_v2.3.0_1024x10.json").string();
    auto sc = sim::parse_scenario(pt_test::one_person_yaml(", metadata: \"" + meta + "\""));
    sim::Simulator s(sc, 1);
    CHECK(s.info().pixels_per_column == 128);
    sim::SimFrame f;
    s.frame(0, f);
    require_same_scan(decode(s, f), f.scan);
    CHECK(f.truth.persons.at(0).points > 4 * 300);  // four times the beams of an OS1-32
}

TEST_CASE("a simulated pcap is IP-fragmented and decodes to the same scans", "[sim][roundtrip]") {
    auto sc = pt_test::scenario("baseline");
    sim::Simulator s(sc, 1);
    const auto dir = pt_test::scratch_dir("sim-roundtrip");
    const std::string pcap = (dir / "b.pcap").string(), meta = (dir / "b.json").string();
    const auto res = sim::write_simulation(s, pcap, "", meta, 3);
    CHECK(res.frames == 3);
    CHECK(res.lidar_packets == 3 * 64);
    CHECK(res.imu_packets == 30);  // 100 Hz over 0.3 s

    io::PcapReader reader(pcap);
    io::UdpDatagram d;
    while (reader.next(d)) {
    }
    CHECK(reader.counters().reassembled == 3 * 64);  // 6464-byte packets need 5 fragments
    CHECK(reader.counters().ipv4_fragments == 3 * 64 * 5);
    CHECK(reader.counters().reassembly_dropped == 0);

    const auto info = ouster::load_metadata(meta);
    std::vector<ouster::LidarScan> scans;
    std::vector<ouster::ImuSample> imu;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& sc2) {
        scans.push_back(sc2);
        return true;
    };
    cb.on_imu = [&](const io::UdpDatagram&, const ouster::ImuSample& smp) { imu.push_back(smp); };
    io::decode_capture(pcap, info, cb);
    REQUIRE(scans.size() == 3);
    sim::SimFrame f;
    for (int i = 0; i < 3; ++i) {
        s.frame(i, f);
        require_same_scan(scans[size_t(i)], f.scan);
    }
    REQUIRE(imu.size() == 30);
    CHECK(imu[0].accel_g[2] == Approx(1.0).margin(0.01));  // level sensor: gravity on +z
}

TEST_CASE("IMU packets show the mounting tilt", "[sim][imu]") {
    // 10 degrees nose down: the accelerometer's +1 g (up) gains a -x part in the sensor frame.
    auto sc = sim::parse_scenario(pt_test::one_person_yaml(", pitch: 10"));
    sim::Simulator s(sc, 1);
    sim::SimFrame f;
    s.frame(0, f);
    double ax = 0, az = 0;
    int n = 0;
    uint64_t last = 0;
    for (const auto& d : s.datagrams(f)) {
        if (d.dst_port != s.info().udp_port_imu) continue;
        const auto smp = ouster::parse_imu_packet(d.payload.data(), d.payload.size());
        REQUIRE(smp);
        CHECK(smp->accel_timestamp_ns > last);
        last = smp->accel_timestamp_ns;
        ax += smp->accel_g[0];
        az += smp->accel_g[2];
        ++n;
    }
    REQUIRE(n == 10);
    CHECK(ax / n == Approx(-std::sin(10 * M_PI / 180)).margin(0.005));
    CHECK(az / n == Approx(std::cos(10 * M_PI / 180)).margin(0.005));
}

TEST_CASE("frame ids wrap at 65536 and the decoder follows them", "[sim][roundtrip]") {
    auto sc = sim::parse_scenario(
        pt_test::one_person_yaml(", frame_id_start: 65534, lidar_mode: 512x20"));
    sim::Simulator s(sc, 1);
    ouster::ScanBatcher batcher(s.info());
    std::vector<uint16_t> ids;
    ouster::LidarScan out;
    sim::SimFrame f;
    for (int i = 0; i < 4; ++i) {
        s.frame(i, f);
        CHECK(f.truth.frame_id == uint16_t(65534 + i));
        for (const auto& d : s.datagrams(f))
            if (d.dst_port == s.info().udp_port_lidar &&
                batcher.add(d.payload.data(), d.payload.size(), out))
                ids.push_back(out.frame_id);
    }
    if (batcher.flush(out)) ids.push_back(out.frame_id);
    CHECK(ids == std::vector<uint16_t>{65534, 65535, 0, 1});
    CHECK(batcher.counters().late_packets == 0);
    // 20 Hz: 50 ms between frames, columns 50 ms / 512 apart.
    CHECK(f.scan.timestamp[1] - f.scan.timestamp[0] == 50000000 / 512);
}

TEST_CASE("a tilted mount: the floor seen in the scan lies across the IMU's gravity",
          "[sim][imu]") {
    // Gravity from the IMU packets and the floor from the decoded points must agree: every floor
    // point sits 1.3 m below the sensor along the measured "up" direction.
    auto sc = sim::parse_scenario(
        "duration: 1\nsensor: {position: [3, 3.5], height: 1.3, pitch: 8, "
        "roll: -4}\nroom: {size: [12, 7], height: 2.8}\n");
    sim::Simulator s(sc, 1);
    sim::SimFrame f;
    s.frame(0, f);
    double up[3] = {0, 0, 0};
    for (const auto& d : s.datagrams(f))
        if (d.dst_port == s.info().udp_port_imu) {
            const auto smp = ouster::parse_imu_packet(d.payload.data(), d.payload.size());
            for (int k = 0; k < 3; ++k) up[k] += smp->accel_g[k];
        }
    const double n = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
    for (double& v : up) v /= n;
    const auto dec = decode(s, f);
    const auto lut = ouster::make_xyz_lut(s.info());
    std::vector<double> xyz;
    ouster::cartesian(dec, lut, xyz);
    int floor = 0, ceiling = 0, below_floor = 0, above_floor = 0, below_ceiling = 0, returns = 0;
    for (size_t i = 0; i < dec.range.size(); ++i) {
        if (!dec.range[i]) continue;
        ++returns;
        const double h = xyz[3 * i] * up[0] + xyz[3 * i + 1] * up[1] + xyz[3 * i + 2] * up[2];
        floor += std::abs(h + 1.3) < 0.04;
        ceiling += std::abs(h - 1.5) < 0.02;
        below_floor += h < -1.36;
        above_floor += std::abs(h + 1.2) < 0.04;  // walls and furniture, same band width
        below_ceiling += std::abs(h - 1.42) < 0.02;
    }
    // Sharp planes where the IMU says they are: a dense band at the floor, none beneath it.
    CHECK(floor > returns / 10);
    CHECK(floor > 5 * above_floor);
    CHECK(below_floor < returns / 1000);
    CHECK(ceiling > 2 * below_ceiling);
    // Nose down 8 degrees: the sensor's +x points below the horizon.
    CHECK(up[0] < -0.1);
}

TEST_CASE("an azimuth window keeps the front half and sends only its packets", "[sim][roundtrip]") {
    auto sc = sim::parse_scenario(pt_test::one_person_yaml(", azimuth_window: [90, 270]"));
    sim::Simulator s(sc, 1);
    // Encoder 90..270 degrees = columns 256..768 of 1024: the half ahead of the sensor (+x).
    REQUIRE(s.info().column_window == std::array<int, 2>{256, 768});
    CHECK(ouster::parse_metadata(sim::metadata_json(s.info())).column_window ==
          s.info().column_window);
    sim::SimFrame f;
    s.frame(0, f);
    int lidar = 0;
    for (const auto& d : s.datagrams(f)) lidar += d.dst_port == s.info().udp_port_lidar;
    CHECK(lidar == 33);  // packets 16..48
    CHECK(f.scan.valid_columns == 513);
    // The decoder closes a windowed scan when the next frame's packets arrive.
    ouster::ScanBatcher batcher(s.info());
    ouster::LidarScan dec;
    bool got = false;
    sim::SimFrame next;
    s.frame(1, next);
    for (const auto* fr : {&f, &next})
        for (const auto& d : s.datagrams(*fr))
            if (!got && d.dst_port == s.info().udp_port_lidar)
                got = batcher.add(d.payload.data(), d.payload.size(), dec);
    REQUIRE(got);
    CHECK(dec.frame_id == 0);
    CHECK(dec.range == f.scan.range);
    CHECK(dec.status == f.scan.status);
    CHECK(dec.timestamp == f.scan.timestamp);
    CHECK(dec.valid_columns == 513);
    const auto lut = ouster::make_xyz_lut(s.info());
    std::vector<double> xyz;
    ouster::cartesian(dec, lut, xyz);
    int behind = 0, ahead = 0;
    for (size_t i = 0; i < dec.range.size(); ++i)
        if (dec.range[i]) (xyz[3 * i] < -0.5 ? behind : ahead)++;
    CHECK(behind == 0);
    CHECK(ahead > 10000);
    CHECK(f.truth.persons.at(0).visible);  // 4 m ahead
}
