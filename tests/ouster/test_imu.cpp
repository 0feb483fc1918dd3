// IMU packets: parse/write round trip, size checks, and the real captures' IMU stream.
#include <catch2/catch.hpp>
#include <cmath>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/imu_packet.h"
#include "persontrack/ouster/metadata.h"
#include "support/paths.h"

using namespace persontrack;
using namespace persontrack::ouster;

// Proves write_imu_packet is the exact inverse of parse_imu_packet, and SI conversions.
TEST_CASE("IMU packet round trip and units") {
    ImuSample s;
    s.sys_timestamp_ns = 111;
    s.accel_timestamp_ns = 222;
    s.gyro_timestamp_ns = 333;
    s.accel_g[0] = 0.5f, s.accel_g[1] = -0.25f, s.accel_g[2] = 1.0f;
    s.gyro_dps[0] = 90.f, s.gyro_dps[1] = -180.f, s.gyro_dps[2] = 0.125f;
    uint8_t buf[kImuPacketSize];
    write_imu_packet(s, buf);
    const auto p = parse_imu_packet(buf, sizeof buf);
    REQUIRE(p);
    CHECK(p->sys_timestamp_ns == 111);
    CHECK(p->accel_timestamp_ns == 222);
    CHECK(p->gyro_timestamp_ns == 333);
    CHECK(p->accel_g[1] == -0.25f);
    CHECK(p->gyro_dps[2] == 0.125f);
    CHECK(p->accel_mps2(2) == Approx(9.80665));
    CHECK(p->gyro_radps(0) == Approx(M_PI / 2));
    CHECK_FALSE(parse_imu_packet(buf, 47));
    CHECK_FALSE(parse_imu_packet(buf, 49));
    CHECK_FALSE(parse_imu_packet(nullptr, 48));
}

// Proves the real IMU stream decodes to a sensor at rest: about 1 g, little rotation, and
// timestamps that increase.
TEST_CASE("real IMU packets read as a sensor at rest") {
    PT_REQUIRE_SAMPLES();
    const std::string base = (pt_test::samples_dir() / "OS-0-32-U1_v2.2.0_1024x10").string();
    const SensorInfo info = load_metadata(base + ".json");
    std::vector<ImuSample> imu;
    io::CaptureCallbacks cb;
    cb.on_imu = [&](const io::UdpDatagram&, const ImuSample& s) { imu.push_back(s); };
    const io::CaptureStats st = io::decode_capture(base + ".pcap", info, cb);
    CHECK(st.imu_datagrams == 10);
    REQUIRE(imu.size() == 10);
    for (size_t i = 0; i < imu.size(); ++i) {
        const auto& s = imu[i];
        const double g = std::sqrt(s.accel_g[0] * s.accel_g[0] + s.accel_g[1] * s.accel_g[1] +
                                   s.accel_g[2] * s.accel_g[2]);
        CHECK(g == Approx(1.0).margin(0.1));
        for (float w : s.gyro_dps) CHECK(std::abs(w) < 5.0f);
        if (i) CHECK(s.sys_timestamp_ns > imu[i - 1].sys_timestamp_ns);
    }
}
