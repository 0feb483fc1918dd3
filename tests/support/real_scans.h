// The first scan of a real capture in ../shared/ouster-samples as points: what kernels replaced
// in lanes are compared on (base: the capture's file name without its extension).
#pragma once

#include <catch2/catch.hpp>
#include <string>

#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/perception/point_lut.h"
#include "persontrack/perception/scan_points.h"
#include "support/paths.h"

namespace pt_test {

inline persontrack::perception::ScanPoints first_real_scan(const std::string& base) {
    using namespace persontrack;
    const auto dir = samples_dir();
    const auto info = ouster::load_metadata((dir / (base + ".json")).string());
    const perception::PointLut lut = perception::make_point_lut(info);
    perception::ScanPoints points;
    bool got = false;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& scan) {
        perception::make_scan_points(scan, lut, points);
        got = true;
        return false;
    };
    io::decode_capture((dir / (base + ".pcap")).string(), info, cb);
    REQUIRE(got);
    return points;
}

}  // namespace pt_test
