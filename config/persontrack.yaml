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
  # SO_RCVBUF asked for each socket. The kernel caps it at net.core.rmem_max; the daemon warns
  # once when it got less (install systemd/99-persontrack.conf to raise the cap).
  receive_buffer_bytes: 8388608
  # An ERROR line goes to clients when no lidar packet arrived for this many seconds.
  no_data_timeout_s: 2.0
  # Timeout of the metadata HTTP request.
  http_timeout_s: 5.0
  # Complete scans waiting for the pipeline; when full, the oldest is dropped (newest wins).
  scan_queue: 2

# The person detection and tracking method (the thesis's Methodology chapter). A preset sets
# every value; keys given here then override single values.
pipeline:
  # "default" (best measured on the scenario suite) or "paper" (the method as written).
  preset: default
  # Seconds between scans (default 0.1). Leave it unset: it is then taken from the sensor's
  # lidar_mode (0.1 at 10 Hz, 0.05 at 20 Hz).
  # frame_period_s: 0.1
  # Also report tentative (not yet confirmed) tracks in a "tentative" array.
  report_tentative: false
  voxel:
    # Super-voxel radius r in metres: a voxel spans at most 2r.
    radius: 0.2
    # Minimum points of a moving voxel; sparser ones are dropped as noise.
    min_points: 3
    # Voxels whose |normal z| exceeds this near the floor are ground and removed.
    ground_normal_z: 0.9
  background:
    # Scans after the first that refine the background model.
    calibration_scans: 4
  classifier:
    # Shape voter: person-sized bounds in metres.
    max_height: 2.3
    min_height: 0.4
    max_width: 1.8
    # Normals voter: mean |n_x| or |n_y| above this votes background.
    normals_share: 0.72
    # Weights of the three voters.
    shape_weight: 1.0
    normals_weight: 1.0
    shadow_weight: 1.0
  tracker:
    # Person classifications needed to confirm a track ...
    confirm_hits: 3
    # ... within this many scans.
    confirm_window: 3
    # Maximum translation between scans in metres at 10 Hz (scaled by the frame period).
    gate_m: 0.5
    # A track dies after this many scans without a match.
    max_missed: 20
    # Past states kept per track.
    history: 30
    # Gate around a missed track's prediction for recovery, metres.
    recover_gate_m: 0.5
    # Radius of the predicted region of interest added around each track, metres.
    roi_radius_m: 0.8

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
  udp:
    # Datagram destinations, unicast or multicast: ["192.0.2.10:7601", "[ff02::1]:7601"].
    destinations: []
    # Maximum UDP payload; a frame that does not fit is split into parts.
    max_datagram_bytes: 1472
    # TTL (hop limit) of multicast datagrams.
    multicast_ttl: 1
  file:
    # JSON Lines file receiving every line; empty disables.
    path: ""
    # Rotate to PATH.1 (PATH.2, ...) when the file would grow past this; 0 never rotates.
    max_bytes: 0
    # Rotated files kept.
    keep: 3
  # Seconds between STATUS lines.
  status_interval_s: 1.0

log:
  # trace, debug, info, warn, error, critical or off.
  level: info
