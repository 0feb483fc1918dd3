// `persontrack dump`: one scan's pixels with their x,y,z as CSV or PCD.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.h"
#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_scans.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/xyz_lut.h"

namespace persontrack::cli {
namespace {

struct DumpOptions {
    std::string pcap, meta, format = "csv", out = "-";
    std::optional<int> frame;
    bool destagger = false;
    int lidar_port = -1;
};

void write_pcd_header(std::FILE* f, int w, int h) {
    std::fprintf(f,
                 "# .PCD v0.7 - persontrack dump (sensor frame, metres)\n"
                 "VERSION 0.7\n"
                 "FIELDS x y z range_mm reflectivity signal near_ir row col\n"
                 "SIZE 4 4 4 4 1 2 2 2 2\n"
                 "TYPE F F F U U U U U U\n"
                 "COUNT 1 1 1 1 1 1 1 1 1\n"
                 "WIDTH %d\nHEIGHT %d\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n",
                 w, h, w * h);
}

void write_scan(std::FILE* f, const ouster::LidarScan& s, const std::vector<double>& xyz,
                const ouster::SensorInfo& info, bool destagger, bool pcd) {
    if (pcd)
        write_pcd_header(f, s.w, s.h);
    else
        std::fprintf(f, "row,col,range_mm,reflectivity,signal,near_ir,x,y,z\n");
    const char* fmt = pcd ? "%.6f %.6f %.6f %u %u %u %u %d %d\n" : nullptr;
    for (int r = 0; r < s.h; ++r) {
        const int shift = ((info.pixel_shift_by_row[r] % s.w) + s.w) % s.w;
        for (int c = 0; c < s.w; ++c) {
            // Destaggered column c shows staggered column c - shift (the SDK's destagger).
            const int src = destagger ? (c - shift + s.w) % s.w : c;
            const size_t i = size_t(r) * s.w + src;
            if (pcd)
                std::fprintf(f, fmt, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], s.range[i],
                             unsigned(s.reflectivity[i]), unsigned(s.signal[i]),
                             unsigned(s.near_ir[i]), r, c);
            else
                std::fprintf(f, "%d,%d,%u,%u,%u,%u,%.6f,%.6f,%.6f\n", r, c, s.range[i],
                             unsigned(s.reflectivity[i]), unsigned(s.signal[i]),
                             unsigned(s.near_ir[i]), xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        }
    }
}

int run_dump(const DumpOptions& o) {
    if (o.format != "csv" && o.format != "pcd") {
        std::cerr << "persontrack dump: --format " << o.format << ": expected csv or pcd\n";
        return kExitUsage;
    }
    const std::string meta = io::metadata_path_for(o.pcap, o.meta);
    if (meta.empty()) {
        std::cerr << "persontrack dump: " << o.pcap << ": no --meta given and no .json beside it\n";
        return kExitUsage;
    }
    if (!std::filesystem::exists(o.pcap)) {
        std::cerr << "persontrack dump: " << o.pcap << ": no such file\n";
        return kExitNoInput;
    }
    ouster::SensorInfo info;
    try {
        info = ouster::load_metadata(meta);
    } catch (const ouster::MetadataError& e) {
        std::cerr << "persontrack dump: " << e.what() << "\n";
        return std::filesystem::exists(meta) ? kExitDataErr : kExitNoInput;
    }
    std::optional<ouster::LidarScan> chosen;
    int first = -1, last = -1;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& s) {
        if (first < 0) first = s.frame_id;
        last = s.frame_id;
        if (!o.frame || s.frame_id == *o.frame) {
            chosen = s;
            return false;
        }
        return true;
    };
    io::CaptureStats st;
    try {
        st = io::decode_capture(o.pcap, info, cb, o.lidar_port);
    } catch (const io::PcapError& e) {
        std::cerr << "persontrack dump: " << e.what() << "\n";
        return kExitDataErr;
    }
    const ouster::PacketFormat pf = ouster::make_packet_format(info);
    const std::string mismatch = ouster::size_mismatch_message(st.batcher, pf);
    if (!mismatch.empty()) std::cerr << "persontrack dump: " << o.pcap << ": " << mismatch << "\n";
    if (!chosen) {
        if (first < 0)
            std::cerr << "persontrack dump: " << o.pcap
                      << ": no complete lidar scan in the capture\n";
        else
            std::cerr << "persontrack dump: " << o.pcap << ": no frame_id " << *o.frame
                      << " (frames " << first << ".." << last << ")\n";
        return kExitDataErr;
    }
    std::vector<double> xyz;
    ouster::cartesian(*chosen, ouster::make_xyz_lut(info), xyz);

    std::FILE* f = stdout;
    if (o.out != "-") {
        f = std::fopen(o.out.c_str(), "w");
        if (!f) {
            std::cerr << "persontrack dump: " << o.out << ": cannot open for writing\n";
            return kExitCantCreat;
        }
    }
    write_scan(f, *chosen, xyz, info, o.destagger, o.format == "pcd");
    const bool ok = std::fflush(f) == 0 && !std::ferror(f);
    if (f != stdout) std::fclose(f);
    if (!ok) {
        std::cerr << "persontrack dump: " << o.out << ": write failed\n";
        return kExitIoErr;
    }
    if (st.pcap.truncated_file) {
        std::cerr << "persontrack dump: " << o.pcap << ": truncated (" << st.pcap.error << ")\n";
        return kExitDataErr;
    }
    return kExitOk;
}

}  // namespace

void add_dump(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<DumpOptions>();
    CLI::App* sub = app.add_subcommand(
        "dump", "Print one scan as rows row,col,range_mm,reflectivity,signal,near_ir,x,y,z");
    sub->add_option("pcap", o->pcap, "Capture (.pcap)")->required();
    sub->add_option("--meta", o->meta, "Sensor metadata JSON (default: the .json beside the pcap)");
    sub->add_option("--frame", o->frame, "The sensor frame_id to dump (default: the first scan)");
    sub->add_flag("--destagger", o->destagger,
                  "Align columns in azimuth (pixel_shift_by_row); default: as measured");
    sub->add_option("--format", o->format, "csv or pcd (ASCII, organized)")
        ->check(CLI::IsMember({"csv", "pcd"}));
    sub->add_option("--out", o->out, "Output file (default: stdout)");
    sub->add_option("--lidar-port", o->lidar_port, "Lidar UDP port (default: from the metadata)");
    sub->callback([o, &exit_code] { exit_code = run_dump(*o); });
}

}  // namespace persontrack::cli
