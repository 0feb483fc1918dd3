// `persontrack dump`: one scan's pixels with their x,y,z as CSV or PCD.
#include <cstdio>
#include <optional>

#include "capture_input.h"
#include "commands.h"
#include "input_error.h"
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
                 "# .PCD v0.7 - persontrack dump (sensor frame, metres; no return: x y z nan)\n"
                 "VERSION 0.7\n"
                 "FIELDS x y z range_mm reflectivity signal near_ir row col\n"
                 "SIZE 4 4 4 4 1 2 2 2 2\n"
                 "TYPE F F F U U U U U U\n"
                 "COUNT 1 1 1 1 1 1 1 1 1\n"
                 "WIDTH %d\nHEIGHT %d\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n",
                 w, h, w * h);
}

// An organized PCD keeps every pixel; one without a return is x y z NaN, as PCL writes them
// (is_dense false), so PCL's filters skip it instead of taking it for a point at the sensor.
void write_pcd_point(std::FILE* f, const ouster::LidarScan& s, const double* p, size_t i, int r,
                     int c) {
    if (s.range[i] == 0)
        std::fprintf(f, "nan nan nan");
    else
        std::fprintf(f, "%.6f %.6f %.6f", p[0], p[1], p[2]);
    std::fprintf(f, " %u %u %u %u %d %d\n", s.range[i], unsigned(s.reflectivity[i]),
                 unsigned(s.signal[i]), unsigned(s.near_ir[i]), r, c);
}

void write_scan(std::FILE* f, const ouster::LidarScan& s, const std::vector<double>& xyz,
                const ouster::SensorInfo& info, bool destagger, bool pcd) {
    if (pcd)
        write_pcd_header(f, s.w, s.h);
    else
        std::fprintf(f, "row,col,range_mm,reflectivity,signal,near_ir,x,y,z\n");
    for (int r = 0; r < s.h; ++r) {
        const int shift = ((info.pixel_shift_by_row[r] % s.w) + s.w) % s.w;
        for (int c = 0; c < s.w; ++c) {
            // Destaggered column c shows staggered column c - shift (the SDK's destagger).
            const int src = destagger ? (c - shift + s.w) % s.w : c;
            const size_t i = size_t(r) * s.w + src;
            if (pcd)
                write_pcd_point(f, s, &xyz[3 * i], i, r, c);
            else
                std::fprintf(f, "%d,%d,%u,%u,%u,%u,%.6f,%.6f,%.6f\n", r, c, s.range[i],
                             unsigned(s.reflectivity[i]), unsigned(s.signal[i]),
                             unsigned(s.near_ir[i]), xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        }
    }
}

// The chosen scan (--frame, else the first); throws CliError when there is none.
ouster::LidarScan find_scan(const CaptureInput& in, const std::optional<int>& frame) {
    std::optional<ouster::LidarScan> chosen;
    int64_t first = -1, last = -1;
    io::CaptureCallbacks cb;
    cb.on_scan = [&](const ouster::LidarScan& s) {
        if (first < 0) first = s.frame_id;
        last = s.frame_id;
        if (!frame || int64_t(s.frame_id) == *frame) {
            chosen = s;
            return false;
        }
        return true;
    };
    const io::CaptureStats st = io::decode_capture(in.pcap, in.info, cb, in.lidar_port);
    judge_decoding("dump", in, st);
    if (!chosen)
        throw CliError(Problem::FrameNotFound, in.pcap,
                       "no frame_id " + std::to_string(*frame) + " (frames " +
                           std::to_string(first) + ".." + std::to_string(last) + ")");
    return std::move(*chosen);
}

void write_out(const DumpOptions& o, const ouster::LidarScan& scan,
               const ouster::SensorInfo& info) {
    std::vector<double> xyz;
    ouster::cartesian(scan, ouster::make_xyz_lut(info), xyz);
    std::FILE* f = stdout;
    if (o.out != "-") {
        f = std::fopen(o.out.c_str(), "w");
        if (!f) throw CliError(Problem::CannotCreate, o.out);
    }
    write_scan(f, scan, xyz, info, o.destagger, o.format == "pcd");
    const bool ok = std::fflush(f) == 0 && !std::ferror(f);
    if (f != stdout) std::fclose(f);
    if (!ok) throw CliError(Problem::WriteFailed, o.out);
}

int run_dump(const DumpOptions& o) {
    try {
        const CaptureInput in = open_capture(o.pcap, o.meta, o.lidar_port);
        write_out(o, find_scan(in, o.frame), in.info);
        return kExitOk;
    } catch (const std::exception&) {
        return report_current("dump", std::current_exception(), o.pcap);
    }
}

}  // namespace

void add_dump(CLI::App& app, int& exit_code) {
    auto o = std::make_shared<DumpOptions>();
    CLI::App* sub = app.add_subcommand(
        "dump", "Print one scan as rows row,col,range_mm,reflectivity,signal,near_ir,x,y,z");
    sub->add_option("pcap", o->pcap, "Capture (.pcap)")->required();
    sub->add_option("--meta", o->meta, "Sensor metadata JSON (default: the .json beside the pcap)");
    sub->add_option("--frame", o->frame, "The sensor frame_id to dump (default: the first scan)")
        ->check(CLI::Range(0, 65535));
    sub->add_flag("--destagger", o->destagger,
                  "Align columns in azimuth (pixel_shift_by_row); default: as measured");
    sub->add_option("--format", o->format,
                    "csv or pcd (ASCII, organized: every pixel, x y z nan where no return)")
        ->check(CLI::IsMember({"csv", "pcd"}));
    sub->add_option("--out", o->out, "Output file (default: stdout)");
    sub->add_option("--lidar-port", o->lidar_port, "Lidar UDP port (default: from the metadata)")
        ->check(CLI::Range(1, 65535));
    sub->callback([o, &exit_code] { exit_code = run_dump(*o); });
}

}  // namespace persontrack::cli
