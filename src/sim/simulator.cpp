// Ray caster: per-pixel rays from the sensor's own beam table, azimuth-binned object groups,
// analytic room with doorways; then the sensor model (noise, dropouts, min range, intensities).
#include "persontrack/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "persontrack/ouster/imu_packet.h"
#include "persontrack/ouster/packet_format.h"
#include "persontrack/ouster/xyz_lut.h"
#include "persontrack/sim/body.h"
#include "persontrack/sim/geometry.h"
#include "persontrack/sim/motion.h"
#include "persontrack/sim/packet_encoder.h"
#include "persontrack/sim/rng.h"
#include "persontrack/sim/sensor_model.h"
#include "persontrack/sim/sensor_motion.h"
#include "persontrack/sim/sensor_response.h"

namespace persontrack::sim {

namespace {

constexpr int kBins = 1024;                  // azimuth bins for culling
constexpr double kCullMargin = 0.05;         // m: beam origins sit off the sensor axis
constexpr uint64_t kImuPeriodNs = 10000000;  // 100 Hz
constexpr uint64_t kLatencyNs = 60000;       // sensor -> capture host
constexpr double kSignalScale = 12000.0;     // photons for albedo 1 at 1 m, normal incidence
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2 * kPi<double>;

// A set of solids with one bounding sphere: an object, a person, a mover.
struct Group {
    V3 centre = V3::Zero();
    double radius = 0;
    uint32_t begin = 0, end = 0;  // into the primitive list
};

struct Bins {  // CSR lists of group indices per azimuth bin, plus groups around the sensor
    std::vector<uint32_t> start, items, always;
};

int bin_of(double azimuth) {
    const int b = int(std::floor((azimuth + kPi<double>) / kTwoPi * kBins));
    return ((b % kBins) + kBins) % kBins;
}

}  // namespace

struct Simulator::State {
    Scenario sc;
    SimOptions opt;
    ouster::SensorInfo info;
    ouster::PacketFormat pf;
    Timeline tl;
    int w = 0, h = 0, frames = 0;
    uint64_t period_ns = 0, start_ns = 0;
    Frame3 mount = Frame3::Identity();  // sensor -> room as mounted
    Frame3 pose = Frame3::Identity();   // sensor -> room this frame (the mount unless it moves)
    V3 pose_t = V3::Zero();
    double yaw_now = 0;              // rad, the sensor's heading in the room, for truth headings
    std::vector<V3> ray_o, ray_d;    // room frame
    std::vector<V3> ray_os, ray_ds;  // sensor frame (for hit points)
    std::vector<uint16_t> ray_bin;
    std::vector<uint8_t> in_window;  // per column: inside the azimuth window
    double col0_azimuth = 0;         // sensor-frame azimuth of column 0
    std::vector<Primitive> static_prims;
    std::vector<Group> static_groups;
    Bins static_bins;
    int mat_wall = 0, mat_floor = 0, mat_ceiling = 0, mat_shoes = 0;
    // Scratch reused between frames.
    std::vector<Primitive> dyn_prims;
    std::vector<Group> dyn_groups;
    Bins dyn_bins;
    std::vector<int> counts;

    CastImage cast_img;  // the "ouster" model's noise-free cast, then its response
    const FamilyResponse* family = nullptr;

    bool legacy = true;         // LEGACY profile: encoder counts, all-ones status
    uint32_t max_range_mm = 0;  // the profile's range field

    void build_bins(const std::vector<Group>& groups, Bins& bins) const;
    void setup();
    int mat(const std::string& name) const;  // material index, 0 for unknown
    void aim_ray(size_t i, const Frame3& r);
    void imu_datagrams(int index, std::vector<io::UdpDatagram>& out) const;
    void follow_sensor(double t_frame);
    // Steps of Simulator::frame.
    void close_group(uint32_t begin, const TruthBox& b);
    ObjectTruth to_truth(const TruthBox& b, int id, const std::string& kind,
                         const std::string& pose_name) const;
    std::vector<int> place_props(double t_frame);
    void place_persons(double t_frame, const std::vector<int>& prop_holder, FrameTruth& truth);
    void place_movers(double t_frame, FrameTruth& truth);
    void cast_scan(int index, SimFrame& out);
    void setup_ouster_model();
    void cast_ouster(int index, SimFrame& out);
    void shade_pixel(size_t i, Rng& rng, SimFrame& out);
    void fill_columns(uint64_t frame_ns, uint16_t frame_id, ouster::LidarScan& scan) const;
    void count_points(FrameTruth& truth) const;
    V3 to_sensor(const V3& p) const { return pose.transpose() * (p - pose_t); }
    double scan_time(double t_frame, double x, double y) const;
    bool cast(size_t i, double& t, int& material, uint32_t& owner, V3& n) const;
    double room_exit(V3 o, V3 d, int& material, V3& n) const;
};

void Simulator::State::build_bins(const std::vector<Group>& groups, Bins& bins) const {
    bins.start.assign(kBins + 1, 0);
    bins.items.clear();
    bins.always.clear();
    std::vector<std::pair<int, int>> span(groups.size(), {0, -1});  // empty: always list
    for (size_t g = 0; g < groups.size(); ++g) {
        const double dx = groups[g].centre.x() - pose_t.x(), dy = groups[g].centre.y() - pose_t.y();
        const double dist = std::hypot(dx, dy), r = groups[g].radius + kCullMargin;
        if (dist <= r) {
            bins.always.push_back(uint32_t(g));
            continue;
        }
        const double az = std::atan2(dy, dx), half = std::asin(r / dist);
        int b0 = int(std::floor((az - half + kPi<double>) / kTwoPi * kBins));
        int b1 = int(std::floor((az + half + kPi<double>) / kTwoPi * kBins));
        span[g] = {b0, b1};
        for (int b = b0; b <= b1; ++b) bins.start[size_t(((b % kBins) + kBins) % kBins) + 1]++;
    }
    for (int b = 0; b < kBins; ++b) bins.start[size_t(b) + 1] += bins.start[size_t(b)];
    bins.items.resize(bins.start[kBins]);
    std::vector<uint32_t> fill(bins.start.begin(), bins.start.end() - 1);
    for (size_t g = 0; g < groups.size(); ++g) {
        if (span[g].second < span[g].first) continue;
        for (int b = span[g].first; b <= span[g].second; ++b)
            bins.items[fill[size_t(((b % kBins) + kBins) % kBins)]++] = uint32_t(g);
    }
}

void Simulator::State::setup() {
    info = make_sensor_info(sc.sensor, sc.base_dir);
    pf = ouster::make_packet_format(info);
    legacy = pf.profile == ouster::LidarProfile::Legacy;
    max_range_mm = legacy ? 0x000fffff : 0x0007ffff;
    tl = build_timeline(sc);
    w = info.columns_per_frame;
    h = info.pixels_per_column;
    frames = int(std::lround(sc.duration * info.frames_per_second));
    period_ns = 1000000000ull / uint64_t(info.frames_per_second);
    start_ns = uint64_t(std::llround((sc.sensor.time_start_s + sc.sensor.clock_offset_s) * 1e9));
    mount = ypr_frame(deg2rad(sc.sensor.yaw_deg), deg2rad(sc.sensor.pitch_deg),
                      deg2rad(sc.sensor.roll_deg));
    pose = mount;
    pose_t = {sc.sensor.position[0], sc.sensor.position[1], sc.sensor.height};

    in_window.assign(size_t(w), 0);
    const int cw0 = info.column_window[0], cw1 = info.column_window[1];
    for (int c = 0; c < w; ++c)
        in_window[size_t(c)] = cw0 <= cw1 ? (c >= cw0 && c <= cw1) : (c >= cw0 || c <= cw1);
    const ouster::XYZLut lut = ouster::make_xyz_lut(info);
    const size_t n = size_t(w) * h;
    ray_o.resize(n);
    ray_d.resize(n);
    ray_os.resize(n);
    ray_ds.resize(n);
    ray_bin.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const V3 d{lut.direction[3 * i] * 1000, lut.direction[3 * i + 1] * 1000,
                   lut.direction[3 * i + 2] * 1000};  // LUT is metres per mm of range
        ray_os[i] = {lut.offset[3 * i], lut.offset[3 * i + 1], lut.offset[3 * i + 2]};
        ray_ds[i] = normalized(d);
        aim_ray(i, pose);
    }
    yaw_now = deg2rad(sc.sensor.yaw_deg);
    // Column 0's azimuth along the beam closest to the optical axis.
    int r0 = 0;
    for (int r = 1; r < h; ++r)
        if (std::abs(info.beam_azimuth_angles[size_t(r)]) <
            std::abs(info.beam_azimuth_angles[size_t(r0)]))
            r0 = r;
    const V3 d0 = ray_ds[size_t(r0) * w];
    col0_azimuth = std::atan2(d0.y(), d0.x()) - deg2rad(-info.beam_azimuth_angles[size_t(r0)]);

    mat_wall = mat(sc.room.wall_material);
    mat_floor = mat(sc.room.floor_material);
    mat_ceiling = mat(sc.room.ceiling_material);
    mat_shoes = mat("rubber");
    for (const ObjectSpec& o : sc.objects) {
        Group g;
        g.begin = uint32_t(static_prims.size());
        const uint8_t m = uint8_t(mat(o.material));
        if (o.type == "cylinder") {
            static_prims.push_back(
                make_cylinder({o.at[0], o.at[1], o.z}, o.radius, o.size[2], m, 0));
        } else {
            static_prims.push_back(make_box({o.at[0], o.at[1], o.z + 0.5 * o.size[2]},
                                            {0.5 * o.size[0], 0.5 * o.size[1], 0.5 * o.size[2]},
                                            yaw_frame(deg2rad(o.yaw_deg)), m, 0));
        }
        g.end = uint32_t(static_prims.size());
        bounding_sphere(static_prims[g.begin], g.centre, g.radius);
        static_groups.push_back(g);
    }
    build_bins(static_groups, static_bins);
    if (sc.sensor.model == SensorModel::Ouster) setup_ouster_model();
}

void Simulator::State::setup_ouster_model() {
    family = &family_response(info.prod_line);
    CastImage& c = cast_img;
    c.w = w;
    c.h = h;
    const size_t n = size_t(w) * h;
    c.t.assign(n, 0.0f);
    c.cosi.assign(n, 1.0f);
    c.material.assign(n, -1);
    c.measured.resize(n);
    for (size_t i = 0; i < n; ++i) c.measured[i] = in_window[i % size_t(w)];
    c.pixel_shift = info.pixel_shift_by_row;
    c.column_spacing_deg = 360.0 / w;
    const auto& alt = info.beam_altitude_angles;
    const auto [lo, hi] = std::minmax_element(alt.begin(), alt.end());
    c.row_spacing_deg = h > 1 ? (*hi - *lo) / (h - 1) : 1.0;
}

// The "ouster" model: cast every ray noise-free, then the sensor response of the whole image
// (its mixed pixels and blooming need the neighbours); truth keeps the pixels that returned.
void Simulator::State::cast_ouster(int index, SimFrame& out) {
    const size_t n = size_t(w) * h;
    for (size_t i = 0; i < n; ++i) {
        cast_img.t[i] = 0;
        cast_img.material[i] = -1;
        double t;
        int material;
        uint32_t owner;
        V3 nrm;
        if (!in_window[i % size_t(w)] || !cast(i, t, material, owner, nrm) ||
            t > sc.sensor.max_range_m)
            continue;
        cast_img.t[i] = float(t);
        cast_img.material[i] = int16_t(material);
        cast_img.cosi[i] = float(std::clamp(-nrm.dot(ray_d[i]), 0.05, 1.0));
        out.owner[i] = owner;
        const V3 q = ray_os[i] + ray_ds[i] * t;
        out.hit_xyz[3 * i] = float(q.x());
        out.hit_xyz[3 * i + 1] = float(q.y());
        out.hit_xyz[3 * i + 2] = float(q.z());
    }
    ouster_response(cast_img, sc.materials, *family, mix_seed(opt.seed, uint64_t(index), 4),
                    max_range_mm, out.scan);
    for (size_t i = 0; i < n; ++i) {
        if (out.scan.range[i] == 0) {
            out.owner[i] = 0;
            std::fill_n(&out.hit_xyz[3 * i], 3, 0.0f);
        } else if (out.owner[i]) {
            counts[out.owner[i]]++;
        }
    }
}

// IMU at 100 Hz: gravity seen through the sensor's tilt and its rotation rate (when it moves),
// plus white noise.
void Simulator::State::imu_datagrams(int index, std::vector<io::UdpDatagram>& out) const {
    const uint64_t t0 = start_ns + uint64_t(index) * period_ns, t1 = t0 + period_ns;
    const bool moves = sc.sensor.motion.any();
    const V3 rest = mount.transpose() * V3::UnitZ();  // accelerometer reads +1 g up at rest
    for (uint64_t t = (t0 + kImuPeriodNs - 1) / kImuPeriodNs * kImuPeriodNs; t < t1;
         t += kImuPeriodNs) {
        const double ts = double(t - start_ns) * 1e-9;  // scenario time
        const V3 g = moves ? sensor_accel_g(sc.sensor, ts) : rest;
        const V3 rate = moves ? sensor_gyro_dps(sc.sensor, ts) : V3::Zero();
        Rng rng(mix_seed(opt.seed, t / kImuPeriodNs, 2));
        ouster::ImuSample smp;
        smp.sys_timestamp_ns = t + 20000;
        smp.accel_timestamp_ns = t;
        smp.gyro_timestamp_ns = t;
        const double an = sc.sensor.accel_noise_g, gn = sc.sensor.gyro_noise_dps;
        smp.accel_g[0] = float(g.x() + an * rng.normal());
        smp.accel_g[1] = float(g.y() + an * rng.normal());
        smp.accel_g[2] = float(g.z() + an * rng.normal());
        const double rates[3] = {rate.x(), rate.y(), rate.z()};
        for (int k = 0; k < 3; ++k) {  // a still sensor's reading is the noise alone (bit for bit)
            const double noise = gn * rng.normal();
            smp.gyro_dps[k] = float(moves ? rates[k] + noise : noise);
        }
        io::UdpDatagram d;
        d.timestamp_ns = opt.host_epoch_ns + t + kLatencyNs;
        d.src_ip = opt.src_ip;
        d.dst_ip = opt.dst_ip;
        d.src_port = uint16_t(info.udp_port_imu);
        d.dst_port = uint16_t(info.udp_port_imu);
        d.payload.resize(ouster::kImuPacketSize);
        ouster::write_imu_packet(smp, d.payload.data());
        out.push_back(std::move(d));
    }
}

void Simulator::State::aim_ray(size_t i, const Frame3& r) {
    ray_o[i] = pose_t + r * ray_os[i];
    ray_d[i] = normalized(r * ray_ds[i]);
    ray_bin[i] = uint16_t(bin_of(std::atan2(ray_d[i].y(), ray_d[i].x())));
}

// A moving sensor: each column's rays leave with the pose at that column's firing time.
void Simulator::State::follow_sensor(double t_frame) {
    pose = sensor_pose(sc.sensor, t_frame);
    yaw_now = std::atan2(pose(1, 0), pose(0, 0));
    const double col_s = 1.0 / (double(w) * info.frames_per_second);
    for (int c = 0; c < w; ++c) {
        const Frame3 r = sensor_pose(sc.sensor, t_frame + c * col_s);
        for (int row = 0; row < h; ++row) aim_ray(size_t(row) * w + c, r);
    }
}

double Simulator::State::scan_time(double t_frame, double x, double y) const {
    const V3 p = to_sensor({x, y, pose_t.z()});
    double a = col0_azimuth - std::atan2(p.y(), p.x());  // the sweep turns clockwise
    a = std::fmod(a, 2 * kPi<double>);
    if (a < 0) a += 2 * kPi<double>;
    return t_frame + a / (2 * kPi<double>) / info.frames_per_second;
}

double Simulator::State::room_exit(V3 o, V3 d, int& material, V3& n) const {
    const double L = sc.room.size[0], W = sc.room.size[1], Hr = sc.room.height;
    const double tx = d.x() > 1e-12 ? (L - o.x()) / d.x() : d.x() < -1e-12 ? -o.x() / d.x() : kInf;
    const double ty = d.y() > 1e-12 ? (W - o.y()) / d.y() : d.y() < -1e-12 ? -o.y() / d.y() : kInf;
    const double tz = d.z() > 1e-12 ? (Hr - o.z()) / d.z() : d.z() < -1e-12 ? -o.z() / d.z() : kInf;
    if (tz <= tx && tz <= ty) {
        material = d.z() > 0 ? mat_ceiling : mat_floor;
        n = {0, 0, d.z() > 0 ? -1.0 : 1.0};
        return tz;
    }
    const bool xwall = tx < ty;
    const double t = xwall ? tx : ty;
    const V3 q = o + d * t;
    const Wall wall =
        xwall ? (d.x() > 0 ? Wall::East : Wall::West) : (d.y() > 0 ? Wall::North : Wall::South);
    const double along = xwall ? q.y() : q.x();
    for (const Doorway& dw : sc.room.doorways) {
        if (dw.wall != wall || std::abs(along - dw.at) > 0.5 * dw.width || q.z() > dw.height)
            continue;
        // Through the doorway into a corridor: its far wall, floor or ceiling.
        const double D = sc.room.corridor_depth;
        const double tf = xwall ? (d.x() > 0 ? (L + D - o.x()) / d.x() : (-D - o.x()) / d.x())
                                : (d.y() > 0 ? (W + D - o.y()) / d.y() : (-D - o.y()) / d.y());
        if (tz < tf) {
            material = d.z() > 0 ? mat_ceiling : mat_floor;
            n = {0, 0, d.z() > 0 ? -1.0 : 1.0};
            return tz;
        }
        material = mat_wall;
        n = xwall ? V3{d.x() > 0 ? -1.0 : 1.0, 0, 0} : V3{0, d.y() > 0 ? -1.0 : 1.0, 0};
        return tf;
    }
    material = mat_wall;
    n = xwall ? V3{d.x() > 0 ? -1.0 : 1.0, 0, 0} : V3{0, d.y() > 0 ? -1.0 : 1.0, 0};
    return t;
}

bool Simulator::State::cast(size_t i, double& t, int& material, uint32_t& owner, V3& n) const {
    const V3 o = ray_o[i], d = ray_d[i];
    t = room_exit(o, d, material, n);
    owner = 0;
    const int bin = ray_bin[i];
    auto test_group = [&](const Group& g, const std::vector<Primitive>& prims) {
        const V3 oc = o - g.centre;
        const double b = oc.dot(d), c = oc.dot(oc) - g.radius * g.radius;
        const double disc = b * b - c;
        if (disc < 0) return;
        const double sq = std::sqrt(disc);
        if (-b + sq <= 0 || -b - sq >= t) return;
        for (uint32_t k = g.begin; k < g.end; ++k) {
            double tk;
            V3 nk;
            if (intersect(prims[k], o, d, 1e-6, t, tk, nk)) {
                t = tk;
                n = nk;
                material = prims[k].material;
                owner = prims[k].owner;
            }
        }
    };
    auto test_bins = [&](const Bins& bins, const std::vector<Group>& groups,
                         const std::vector<Primitive>& prims) {
        for (uint32_t k : bins.always) test_group(groups[k], prims);
        for (uint32_t k = bins.start[size_t(bin)]; k < bins.start[size_t(bin) + 1]; ++k)
            test_group(groups[bins.items[k]], prims);
    };
    test_bins(static_bins, static_groups, static_prims);
    test_bins(dyn_bins, dyn_groups, dyn_prims);
    return std::isfinite(t);
}

Simulator::Simulator(Scenario scenario, uint64_t seed)
    : Simulator(std::move(scenario), SimOptions{seed}) {}

Simulator::Simulator(Scenario scenario, const SimOptions& options)
    : state_(std::make_unique<State>()) {
    state_->sc = std::move(scenario);
    state_->opt = options;
    state_->setup();
}

Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

const Scenario& Simulator::scenario() const { return state_->sc; }
const ouster::SensorInfo& Simulator::info() const { return state_->info; }
const ouster::PacketFormat& Simulator::format() const { return state_->pf; }
int Simulator::frame_count() const { return state_->frames; }
double Simulator::frame_period_s() const { return 1.0 / state_->info.frames_per_second; }

void Simulator::State::close_group(uint32_t begin, const TruthBox& b) {
    Group g;
    g.begin = begin;
    g.end = uint32_t(dyn_prims.size());
    g.centre = b.centre;
    g.radius =
        0.5 * std::sqrt(b.width * b.width + b.length * b.length + b.height * b.height) + 0.02;
    dyn_groups.push_back(g);
}

ObjectTruth Simulator::State::to_truth(const TruthBox& b, int id, const std::string& kind,
                                       const std::string& pose_name) const {
    ObjectTruth o;
    o.id = id;
    o.kind = kind;
    const V3 c = to_sensor(b.centre);
    o.x = c.x();
    o.y = c.y();
    o.z = c.z();
    o.width = b.width;
    o.length = b.length;
    o.height = b.height;
    double hd = b.heading - yaw_now;
    hd = std::atan2(std::sin(hd), std::cos(hd));
    o.heading = hd;
    o.pose = pose_name;
    return o;
}

int Simulator::State::mat(const std::string& name) const {
    return std::max(0, find_material(sc.materials, name));
}

// Props lying about (not held); returns who holds each prop (-1: nobody).
std::vector<int> Simulator::State::place_props(double t_frame) {
    std::vector<int> holder(sc.props.size(), -1);
    for (size_t p = 0; p < sc.props.size(); ++p) {
        const PropState ps = prop_state(sc, tl, int(p), t_frame);
        holder[p] = ps.holder;
        if (ps.holder >= 0) continue;
        const PropSpec& spec = sc.props[p];
        const uint32_t begin = uint32_t(dyn_prims.size());
        const uint8_t m = uint8_t(mat(spec.material));
        dyn_prims.push_back(make_box({ps.at[0], ps.at[1], 0.5 * spec.size[2]},
                                     {0.5 * spec.size[0], 0.5 * spec.size[1], 0.5 * spec.size[2]},
                                     Frame3::Identity(), m, 0));
        TruthBox b;
        b.centre = dyn_prims.back().c;
        b.width = spec.size[1];
        b.length = spec.size[0];
        b.height = spec.size[2];
        close_group(begin, b);
    }
    return holder;
}

void Simulator::State::place_persons(double t_frame, const std::vector<int>& prop_holder,
                                     FrameTruth& truth) {
    for (size_t p = 0; p < sc.persons.size(); ++p) {
        const PersonSpec& spec = sc.persons[p];
        BodyState st = person_state(tl.persons[p], t_frame);
        if (!st.present) continue;
        st = person_state(tl.persons[p], scan_time(t_frame, st.x, st.y));
        if (!st.present) continue;
        const PropSpec* held = nullptr;
        int held_mat = 0;
        for (size_t q = 0; q < sc.props.size(); ++q)
            if (prop_holder[q] == int(p)) {
                held = &sc.props[q];
                held_mat = mat(held->material);
            }
        if (!held) st.pose = st.pose == "carry" ? "walk" : st.pose;
        MaterialIds ids{mat(spec.shirt), mat(spec.trousers),
                        mat(spec.skin),  mat(spec.hair),
                        mat_shoes,       spec.stripes.empty() ? -1 : mat(spec.stripes)};
        const uint32_t begin = uint32_t(dyn_prims.size());
        const TruthBox b = add_person(spec, st, ids, held, held_mat, uint32_t(spec.id), dyn_prims);
        close_group(begin, b);
        truth.persons.push_back(to_truth(b, spec.id, "person", st.pose));
    }
}

void Simulator::State::place_movers(double t_frame, FrameTruth& truth) {
    for (const MoverSpec& m : sc.movers) {
        MoverState ms = mover_state(m, t_frame);
        if (m.kind != "door") ms = mover_state(m, scan_time(t_frame, ms.x, ms.y));
        const uint32_t begin = uint32_t(dyn_prims.size());
        const TruthBox b = add_mover(m, ms, mat(m.material), uint32_t(m.id), dyn_prims);
        close_group(begin, b);
        truth.movers.push_back(to_truth(b, m.id, m.kind,
                                        m.kind == "door" ? (ms.moving ? "swinging" : "still")
                                                         : (ms.moving ? "moving" : "still")));
    }
}

// Pixel i: the cast ray through the sensor model (noise, dropout, faint returns, intensities).
void Simulator::State::shade_pixel(size_t i, Rng& rng, SimFrame& out) {
    ouster::LidarScan& scan = out.scan;
    scan.range[i] = 0;
    scan.signal[i] = 0;
    scan.reflectivity[i] = 0;
    if (!in_window[i % size_t(w)]) {  // outside the azimuth window: no data at all
        scan.near_ir[i] = 0;
        return;
    }
    double t;
    int material;
    uint32_t owner;
    V3 nrm;
    const bool hit = cast(i, t, material, owner, nrm);
    const Material& m = sc.materials[size_t(material)];
    const SensorSpec& ss = sc.sensor;
    const double u_drop = rng.uniform(), noise = rng.normal(), u_sig = rng.normal();
    const double u_nir = rng.normal();
    const double ambient = hit ? m.ambient : 0.05;
    scan.near_ir[i] = uint16_t(std::clamp(30.0 + 420.0 * ambient + 10.0 * u_nir, 0.0, 65535.0));
    if (!hit || t < ss.min_range_m || t > ss.max_range_m) return;
    if (u_drop < ss.dropout + m.dropout) return;
    const double cosi = std::clamp(-nrm.dot(ray_d[i]), 0.05, 1.0);
    const double r = std::max(t + ss.range_noise_m * noise, 0.001);
    const uint32_t mm = uint32_t(std::min<double>(std::lround(r * 1000.0), max_range_mm));
    if (mm == 0) return;
    const double sig = m.reflectivity * cosi * kSignalScale / std::max(r * r, 0.25);
    const double photons = sig + std::sqrt(sig) * u_sig;  // shot noise
    if (photons < 3.0) return;  // too faint to detect: dark surfaces far away or at grazing angles
    scan.range[i] = mm;
    scan.signal[i] = uint16_t(std::clamp(photons, 1.0, 65535.0));
    // Calibrated reflectivity: albedo, a little incidence falloff, a few percent noise.
    const double refl = m.reflectivity * (0.3 + 0.7 * cosi) * (1.0 + 0.05 * rng.normal());
    scan.reflectivity[i] =
        uint8_t(refl <= 1.0 ? std::clamp(std::lround(refl * 100.0), 1L, 100L)
                            : std::clamp(100L + std::lround((refl - 1.0) * 20.0), 101L, 255L));
    out.owner[i] = owner;
    if (owner) counts[owner]++;
    const V3 q = ray_os[i] + ray_ds[i] * t;
    out.hit_xyz[3 * i] = float(q.x());
    out.hit_xyz[3 * i + 1] = float(q.y());
    out.hit_xyz[3 * i + 2] = float(q.z());
}

void Simulator::State::cast_scan(int index, SimFrame& out) {
    Rng rng(mix_seed(opt.seed, uint64_t(index), 1));
    if (out.scan.w != w || out.scan.h != h) out.scan = ouster::LidarScan(w, h, false);
    const size_t n = size_t(w) * h;
    out.owner.assign(n, 0);
    out.hit_xyz.assign(3 * n, 0.0f);
    int max_id = 0;
    for (const auto& p : sc.persons) max_id = std::max(max_id, p.id);
    for (const auto& m : sc.movers) max_id = std::max(max_id, m.id);
    counts.assign(size_t(max_id) + 1, 0);
    if (sc.sensor.model == SensorModel::Ouster) return cast_ouster(index, out);
    for (size_t i = 0; i < n; ++i) shade_pixel(i, rng, out);
}

// Column headers as the decoder leaves them: outside the window it keeps nothing (status 0).
void Simulator::State::fill_columns(uint64_t frame_ns, uint16_t frame_id,
                                    ouster::LidarScan& scan) const {
    std::fill(scan.flags.begin(), scan.flags.end(), uint8_t(0));
    int valid = 0;
    for (int c = 0; c < w; ++c) {
        const bool in = in_window[size_t(c)];
        valid += in;
        scan.timestamp[size_t(c)] = in ? frame_ns + uint64_t(c) * period_ns / uint64_t(w) : 0;
        scan.measurement_id[size_t(c)] = in ? uint16_t(c) : 0;
        scan.status[size_t(c)] = !in ? 0 : legacy ? 0xffffffffu : 0x1u;
        scan.encoder_count[size_t(c)] =
            in && legacy ? uint32_t(uint64_t(c) * 90112 / uint64_t(w)) : 0;
    }
    scan.frame_id = frame_id;
    scan.init_id = legacy ? 0 : info.init_id;
    scan.prod_sn = legacy ? 0 : std::strtoull(info.prod_sn.c_str(), nullptr, 10);
    scan.packets = 0;
    for (int c = 0; c < w; c += pf.columns_per_packet)
        for (int k = c; k < std::min(w, c + pf.columns_per_packet); ++k)
            if (in_window[size_t(k)]) {
                ++scan.packets;
                break;
            }
    scan.valid_columns = valid;
}

void Simulator::State::count_points(FrameTruth& truth) const {
    for (auto* list : {&truth.persons, &truth.movers})
        for (auto& o : *list) {
            o.points = counts[size_t(o.id)];
            o.visible = o.points >= kVisibleMinPoints;
        }
}

void Simulator::frame(int index, SimFrame& out) {
    State& s = *state_;
    const double t_frame = double(index) / s.info.frames_per_second;
    const uint64_t frame_ns = s.start_ns + uint64_t(index) * s.period_ns;
    out.index = index;
    out.truth = FrameTruth{};
    out.truth.index = index;
    out.truth.frame_id = uint16_t((s.sc.sensor.frame_id_start + index) & 0xffff);
    out.truth.sensor_time_ns = frame_ns;
    // Moving things, each posed at the moment the sweep passes over it (rolling shutter).
    if (s.sc.sensor.motion.any()) s.follow_sensor(t_frame);
    s.dyn_prims.clear();
    s.dyn_groups.clear();
    const std::vector<int> prop_holder = s.place_props(t_frame);
    s.place_persons(t_frame, prop_holder, out.truth);
    s.place_movers(t_frame, out.truth);
    s.build_bins(s.dyn_groups, s.dyn_bins);
    s.cast_scan(index, out);
    s.fill_columns(frame_ns, out.truth.frame_id, out.scan);
    s.count_points(out.truth);
}

std::vector<io::UdpDatagram> Simulator::datagrams(const SimFrame& f) const {
    const State& s = *state_;
    std::vector<io::UdpDatagram> out;
    const auto packets = encode_lidar_packets(s.pf, f.scan);
    const int cpp = s.pf.columns_per_packet;
    for (size_t k = 0; k < packets.size(); ++k) {
        bool any = false;  // the sensor sends no packet wholly outside the azimuth window
        for (int c = int(k) * cpp; c < std::min(int(k + 1) * cpp, s.w); ++c)
            any = any || s.in_window[size_t(c)];
        if (!any) continue;
        io::UdpDatagram d;
        const int last = std::min(int(k + 1) * cpp, s.w) - 1;  // sent once its last column is
        d.timestamp_ns = s.opt.host_epoch_ns + s.start_ns + uint64_t(f.index) * s.period_ns +
                         uint64_t(last) * s.period_ns / uint64_t(s.w) + kLatencyNs;
        d.src_ip = s.opt.src_ip;
        d.dst_ip = s.opt.dst_ip;
        d.src_port = uint16_t(s.info.udp_port_lidar);
        d.dst_port = uint16_t(s.info.udp_port_lidar);
        d.payload = packets[k];
        out.push_back(std::move(d));
    }
    s.imu_datagrams(f.index, out);
    std::stable_sort(out.begin(), out.end(),
                     [](const io::UdpDatagram& a, const io::UdpDatagram& b) {
                         return a.timestamp_ns < b.timestamp_ns;
                     });
    return out;
}

}  // namespace persontrack::sim
