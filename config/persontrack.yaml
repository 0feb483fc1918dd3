# persontrackd configuration: every key, with its default. Every key is optional; delete what
# you do not change. Check a file with `persontrackd --config FILE --check-config`; override one
# key on the command line with `--set key.path=value` (repeatable).
# Errors name FILE:LINE:COL and the key; the daemon then exits with code 78.

sensor:
  # Sensor hostname or IP. When set, metadata is fetched from
  # http://HOST/api/v1/sensor/metadata at start and again after the sensor restarts
  # (init_id change); the file below is then only a fallback. Empty: use the file.
  host: ""
  # Sensor metadata JSON (legacy flat or nested format), as saved by the Ouster tools.
  metadata: /etc/persontrack/sensor.json
  # UDP ports the sensor sends lidar and IMU packets to (0 picks a free port, for tests).
  lidar_port: 7502
  imu_port: 7503
  # Local address to receive on: "0.0.0.0" (all IPv4), "::" (IPv6 and IPv4), or one address.
  bind: "0.0.0.0"
  # Multicast group the sensor sends to (IPv4 224.0.0.0/4 or IPv6 ff00::/8); empty: unicast.
  multicast_group: ""
  # Accept packets only from this source address (others are dropped and counted); empty: all.
  source_filter: ""
  # Let other sockets bind the same UDP ports (SO_REUSEADDR). false: a port another process
  # holds (say a second persontrackd) stops the start with exit 74 instead of the two sharing
  # the packets. With multicast_group set the ports are always shared, as group members do.
  reuse_port: false
  # SO_RCVBUF asked for each socket. The kernel caps it at net.core.rmem_max; the daemon warns
  # once when it got less (install systemd/99-persontrack.conf to raise the cap).
  receive_buffer_bytes: 8388608
  # No lidar packet for this many seconds: an ERROR line to clients (and to clients connecting
  # later, after VERSION), the tracks end and the background is rebuilt once data is back.
  no_data_timeout_s: 2.0
  # Timeout of each HTTP request to the sensor (metadata, sensor.configure).
  http_timeout_s: 5.0
  # Complete scans waiting for the pipeline; when full, the oldest is dropped (newest wins).
  scan_queue: 2
  # First contact (docs/sensor-setup.md): at start, set the sensor (sensor.host above) to send
  # here, through its HTTP API (/api/v1/sensor/config, FW 2.x and 3.x): udp_dest below,
  # udp_port_lidar/udp_port_imu = lidar_port/imu_port, operating_mode NORMAL, and the modes
  # below that are not "". Only values that differ are sent; the sensor then reinitialises
  # (the daemon waits for it) and the metadata is fetched afterwards. Not persisted on the
  # sensor: it is redone at every start. Needs fixed (non-zero) ports.
  configure: false
  # Where the sensor sends: "auto" (this host's address on the route to the sensor, or
  # multicast_group when set) or an IP address.
  udp_dest: auto
  # 512x10, 512x20, 1024x10, 1024x20, 2048x10, 4096x5; "" keeps the sensor's.
  lidar_mode: ""
  # TIME_FROM_INTERNAL_OSC, TIME_FROM_SYNC_PULSE_IN, TIME_FROM_PTP_1588; "" keeps the sensor's.
  timestamp_mode: ""
  # Lidar packet profile: LEGACY, RNG19_RFL8_SIG16_NIR16, RNG15_RFL8_NIR8,
  # RNG19_RFL8_SIG16_NIR16_DUAL; "" keeps the sensor's.
  udp_profile_lidar: ""
  # Seconds to wait for the sensor to report RUNNING again after a change.
  reinit_timeout_s: 60.0

# The person detection and tracking method (the thesis's Methodology chapter). A preset sets
# every value; keys given here then override single values.
pipeline:
  # "default" (best measured on the scenario suite) or "paper" (the method as written).
  preset: default
  # Seconds between scans (default 0.1). Leave it unset: it is then taken from the sensor's
  # lidar_mode (0.1 at 10 Hz, 0.05 at 20 Hz).
  # frame_period_s: 0.1
  # Every value below is the "default" preset's; they are commented out so that the
  # preset chooses them. Uncomment a line to override that one value.
  # (Written by tools/gen-config-pipeline from params.h.)
  voxel:
    # m, r: a voxel holds points within r of its search point (<= 2r)
    # radius: 0.2
    # points, minimum density of a moving voxel (Alg. 2)
    # min_points: 3
    # m, returns closer than this (sensor mount, dust) are ignored
    # min_range: 0.3
    # |n_z| above this (near the floor) marks a ground voxel
    # ground_normal_z: 0.9
    # m above the estimated floor within which flat voxels are ground
    # ground_max_height: 0.3
    # m above the floor where any voxel is ground (noisy normals)
    # floor_band: 0.06
  background:
    # scans after the first that refine the model (4.2.1)
    # calibration_scans: 4
    # points within radius_factor * r of a background voxel centre are static
    # radius_factor: 2.0
    # drop background voxels that the sensor now sees through
    # retire_see_through: true
    # m, range beyond a voxel's own range that counts as seen-through
    # see_through_margin: 0.4
    # share of a voxel's pixels seen through in one scan
    # see_through_share: 0.6
    # consecutive seen-through scans before the voxel is retired
    # retire_scans: 5
    # scans a moving voxel must stay put (no track near) to join the model, e.g. a wall revealed
    # from a start-up shadow; 0 = never
    # absorb_static_scans: 10
    # m, range change per scan still counted as "put"
    # absorb_tolerance: 0.05
    # A track born after the model is ready that stays within unmoved_radius of its birthplace
    # this long is a revealed surface, not a person: its object joins the model. 0 = never.
    # absorb_unmoved_track_s: 2.0
    # m
    # unmoved_radius: 0.3
    # Persons walk into view: a track born after start-up is not reported before it has moved
    # hold_unmoved_radius from where it appeared (a revealed corner's centroid jitters less: up
    # to ~0.2 m when persons pass in front of it; a walker is past that when confirmed).
    # hold_unmoved_new_tracks: true
    # m
    # hold_unmoved_radius: 0.2
  segmentation:
    # m added to w_D (eq. 4.1) so voxels separated by one beam gap link
    # link_margin: 0.1
    # beam spacings at the voxel's range also added to w_D
    # link_gap_beams: 1.3
    # m, cap of that beam-gap allowance (far, sparse voxels)
    # link_max_gap: 0.4
    # signal counts, floor of sqrt(w_I) (single-point voxels)
    # intensity_min_sigma: 8.0
    # reflectivity units, floor of sqrt(w_R)
    # reflectivity_min_sigma: 4.0
    # apply eq. 4.2
    # use_intensity: true
    # apply eq. 4.3
    # use_reflectivity: true
    # Persons side by side chain into one object; split it into one object per head.
    # split_persons: true
    # m, only objects wider than one person are split
    # split_min_width: 0.7
    # m, and with a body's depth (walls have none)
    # split_min_length: 0.1
    # m below the object's top where heads are looked for
    # split_head_band: 0.45
    # m, closest two heads
    # split_head_separation: 0.3
    # m the top heights must dip between two heads
    # split_head_dip: 0.2
    # A person against a desk or beside a cart chains into one object too long for a person; an
    # object that is no person gives up the column around its top if the rest is low.
    # split_furniture: true
    # m around the top's ground position
    # furniture_column_radius: 0.35
    # m the top must rise above the rest of the object
    # furniture_rise: 0.5
  classifier:
    # m, tallest person
    # max_height: 2.3
    # m, shortest upright person
    # min_height: 1.0
    # m, the same for a person cut off by the field of view
    # min_height_clipped: 0.5
    # m, arms fully extended
    # max_width: 1.8
    # m, the short horizontal side of a person
    # max_length: 1.0
    # width may exceed height at most by this factor
    # max_aspect: 1.2
    # points, objects smaller than this vote background by shape
    # min_points: 8
    # m a person's lowest point may float above the lowest visible floor (0 = no check): lamps,
    # shelves, treetops are no persons
    # max_floor_gap: 0.6
    # mean |n_x| or |n_y| share above this votes background
    # normals_share: 0.72
    # measure the share along the object's own wall axis
    # normals_rotation_invariant: true
    # With rotation invariance a coherent-normal object is a wall only if it is also flat: the
    # RMS of its voxel means off their best plane is below both of these (0 disables one). m,
    # absolute
    # wall_plane_rms: 0.05
    # relative to the object's width (a person is ~0.03)
    # wall_flatness: 0.012
    # run the shadow voter
    # shadow: true
    # share of an object's azimuth span inside a closer object's shadow
    # shadow_overlap: 0.5
    # deg widening the occluder's angular span
    # shadow_margin_deg: 1.0
    # Vote weights. Shadow at half: a person half hidden behind another still counts when shape
    # says person and normals do not object (the paper weighs all three alike).
    # shape_weight: 1.0
    # normals_weight: 1.0
    # shadow_weight: 0.5
  tracker:
    # Track Threshold: consecutive person classifications to confirm
    # confirm_hits: 3
    # scans a tentative track may take to reach it, then dropped
    # confirm_window: 3
    # m, max inter-scan translation at 10 Hz, scaled by frame period
    # gate_m: 0.5
    # scans without a person match before a track is deleted
    # max_missed: 20
    # past states kept per track
    # history: 30
    # m, gate around the constant-velocity prediction (Alg. 3)
    # recover_gate_m: 0.5
    # m, sphere around each predicted centre fed to movement detection
    # roi_radius_m: 0.8
    # Looser person conditions of recover by distance (Alg. 3, line 6). m
    # recover_max_height: 2.4
    # m
    # recover_max_width: 2.0
    # m
    # recover_max_length: 1.5
    # m
    # recover_min_height: 0.3
    # recover_min_points: 5
    # Future-work options (thesis ch. 6), named; "paper" preset keeps the method as written.
    # Defaults (measured best over the suite, tools/scenarios/RESULTS.md): constant-velocity
    # Kalman prediction, hungarian assignment, growing gate, recovery moving the centre,
    # occlusion coasting. The prediction is "shift" (last shift), "history" (fit over kept
    # states) or "kalman"; the assignment is "gnn" or "hungarian".
    # prediction: kalman
    # assignment: hungarian
    # gate scales with (missed + 1), capped at 3x
    # gate_grows_with_missed: true
    # a recovered object also moves the track (damped)
    # recover_updates_centre: true
    # a missed track hidden behind something closer does not age
    # coast_occluded: true
    # scans a hidden track may coast on top of max_missed
    # max_coast: 30
    # s of constant velocity a prediction adds at most; 0 = no cap
    # max_extrapolate_s: 2.0
    # A confirmed track missed for more scans than this is reported "coasting" (kept, but not
    # seen now) instead of "confirmed"; -1 reports every live confirmed track as confirmed.
    # report_missed: 2
    # a missed track is reported where it is predicted to be
    # report_predicted: true
    # m/s^2, process noise of the constant-velocity Kalman filter
    # kalman_accel: 2.0
    # m, measurement noise of a person centroid
    # kalman_meas: 0.08
    # Re-identification: a track confirmed within revive_radius_m of where a lost track was last
    # seen, at most revive_s after it was deleted and within revive_height_m of its mean height,
    # continues the lost track's id. 0 s turns it off.
    # revive_s: 15.0
    # revive_radius_m: 2.0
    # 0 = any height
    # revive_height_m: 0.2
    # A confirmed track unmatched this long (hidden where the person vanished) is revived like a
    # lost one: the new track takes its id and it goes. 0 = only deleted tracks are revived.
    # revive_stale_s: 2.0
    # Such a hidden track is revived farther than revive_radius_m when it was unseen long enough
    # for a person walking at this speed to get there (behind the occluder, they walked on).
    # revive_speed_mps: 1.2
    # A track missed last scan also matches persons near where it was last seen, not only near
    # its prediction: a hidden person may have stopped or turned back.
    # match_last_seen: true
  # also fill FrameResult::tentative
  # report_tentative: false
  # ROIs add points in front of the background only
  # roi_skip_background_surface: true
  # m a ROI point must lie in front of the background surface
  # roi_surface_margin: 0.15
  # fill FrameResult::debug (objects, voxels, votes, point labels)
  # debug: false

output:
  tcp:
    # Where clients connect ("HOST:PORT", "[::1]:PORT" for IPv6; empty disables TCP).
    listen: "127.0.0.1:7600"
    # Further connections are refused while this many clients are connected.
    max_clients: 16
    # Lines queued per client; a client that does not read loses lines past this (counted and
    # told with an ERROR line) and never slows the others.
    queue_lines: 256
    # A client that lost this many lines in a row is disconnected.
    disconnect_dropped: 1000
    # Kernel send buffer per client (SO_SNDBUF); with queue_lines it bounds memory per client.
    send_buffer_bytes: 262144
  udp:
    # Datagram destinations, unicast or multicast: ["192.0.2.10:7601", "[ff02::1]:7601"].
    destinations: []
    # Maximum UDP payload; a frame that does not fit is split into parts.
    max_datagram_bytes: 1472
    # TTL (hop limit) of multicast datagrams.
    multicast_ttl: 1
    # Seconds between VERSION datagrams (one is sent at start and after a reload or a sensor
    # restart too), so a listener that joins later learns proto_major; 0: only those.
    version_interval_s: 10.0
  file:
    # JSON Lines file receiving every line; empty disables. A VERSION line comes first in each
    # file (at start, after each rotation, and when the sensor or preset changes).
    path: ""
    # Rotate to PATH.1 (PATH.2, ...) when the file would grow past this; 0 never rotates.
    max_bytes: 0
    # Rotated files kept.
    keep: 3
  # Seconds between STATUS lines.
  status_interval_s: 1.0

log:
  # trace, debug, info, warn, error, critical or off. debug adds a line per processed scan
  # (tracks, timings) and the reasons for each reset; trace adds packet anomalies (at most a
  # few lines every 10 s each).
  level: info
