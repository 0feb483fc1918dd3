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
  # preset chooses them. Uncomment a line to override that one value. (Written by
  # tools/gen-config-pipeline from the settings table, src/perception/settings.cpp.)
  mixed_pixels:
    # Drop mixed pixels from the scans that build the background model: a return alone inside a
    # depth step's gap along its row (the footprint straddled the edge) is no surface, and would
    # make open space background (paper: false)
    # enabled: true
    # Also drop them on every scan after the model is built (then one-column slivers of partly
    # hidden persons go too)
    # while_tracking: false
    # A depth step is more than this (m; 0 <= x <= 1000)
    # step_min_m: 0.3
    # ... and more than this share of the range (0 <= x <= 1)
    # step_share: 0.05
  voxel:
    # r: a voxel holds the points within r of its search point (so it spans at most 2r) (m; 0 <
    # x <= 5)
    # radius: 0.2
    # Minimum density of a moving voxel (Alg. 2) (points; 0 <= x <= 1000000)
    # min_points: 3
    # Far away, where a voxel's 2r x 2r square holds fewer pixels than min_points, the minimum
    # is that many pixels (at least 1) times this share; 0 = min_points always (0 <= x <= 1000)
    # min_points_pixel_share: 1.0
    # Returns closer than this (sensor mount, dust) are ignored (m; 0 <= x <= 1000)
    # min_range: 0.3
    # |n_z| above this (near the floor) marks a ground voxel (0 <= x <= 1)
    # ground_normal_z: 0.9
    # Height above the estimated floor within which flat voxels are ground (m; 0 <= x <= 1000)
    # ground_max_height: 0.3
    # Height above the floor where any voxel is ground (noisy normals) (m; 0 <= x <= 1000)
    # floor_band: 0.06
  background:
    # Scans after the first that refine the model (4.2.1) (scans; 0 <= x <= 1000000)
    # calibration_scans: 4
    # Points within radius_factor * r of a background voxel centre are static (0 <= x <= 1000)
    # radius_factor: 2.0
    # Drop background voxels that the sensor now sees through (paper: false)
    # retire_see_through: true
    # Range beyond a voxel's own range that counts as seen-through (m; 0 <= x <= 1000)
    # see_through_margin: 0.4
    # Share of a voxel's pixels seen through in one scan (0 <= x <= 1)
    # see_through_share: 0.6
    # Consecutive seen-through scans before the voxel is retired (scans; 0 <= x <= 1000000)
    # retire_scans: 5
    # Scans a moving voxel must stay put (no track near) to join the model, e.g. a wall revealed
    # from a start-up shadow; 0 = never (scans; 0 <= x <= 1000000; paper: 0)
    # absorb_static_scans: 10
    # Range change per scan still counted as "put" (m; 0 <= x <= 1000)
    # absorb_tolerance: 0.05
    # A track born after the model is ready that stays within unmoved_radius of its birthplace
    # this long is a revealed surface, not a person: its object joins the model. 0 = never (s; 0
    # <= x <= 1000000; paper: 0.0)
    # absorb_unmoved_track_s: 2.0
    # The radius of absorb_unmoved_track_s (m; 0 <= x <= 1000)
    # unmoved_radius: 0.3
    # unmoved_radius applies to the track's centre smoothed over this span, measured from its
    # mean over the first span (a static thing seen in fragments jumps by more than the radius
    # scan to scan; a raw jump of twice the radius is a move); a track unmoved only so is
    # absorbed two spans later. 0 = the raw centre (s; 0 <= x <= 1000000)
    # unmoved_smoothing_s: 0.75
    # A track seen since start-up that stays within unmoved_radius this long is a person-sized
    # thing (coat stand, plant, a pillar cut by the view), not a person: its object joins the
    # model; a person standing from start-up is tracked again once it walks. 0 = never (s; 0 <=
    # x <= 1000000; paper: 0.0)
    # absorb_startup_unmoved_s: 1e+01
    # Persons walk into view: a track born after start-up is not reported before it has moved
    # hold_unmoved_radius from where it appeared (a revealed corner's centroid jitters less: up
    # to ~0.2 m when persons pass in front of it; a walker is past that when confirmed) (paper:
    # false)
    # hold_unmoved_new_tracks: true
    # The radius of hold_unmoved_new_tracks (m; 0 <= x <= 1000)
    # hold_unmoved_radius: 0.2
    # On a levelled view (a tilted sensor) a floor voxel makes static only the points within
    # this height of its centre (or of its own farthest point), not its whole radius_factor * r
    # sphere, which swallowed the lower legs of persons. 0 = sphere (m; 0 <= x <= 1000; paper:
    # 0.0)
    # floor_cover_m: 0.1
  segmentation:
    # Added to w_D (eq. 4.1) so voxels separated by one beam gap link (m; 0 <= x <= 1000)
    # link_margin: 0.1
    # Beam spacings at the voxel's range also added to w_D (beam spacings; 0 <= x <= 1000)
    # link_gap_beams: 1.3
    # Cap of that beam-gap allowance (far, sparse voxels) (m; 0 <= x <= 1000)
    # link_max_gap: 0.4
    # Floor of sqrt(w_I) (single-point voxels) (signal counts; 0 <= x <= 1000)
    # intensity_min_sigma: 8.0
    # Floor of sqrt(w_R) (reflectivity units; 0 <= x <= 1000)
    # reflectivity_min_sigma: 4.0
    # Apply eq. 4.2
    # use_intensity: true
    # Apply eq. 4.3
    # use_reflectivity: true
    # Persons side by side chain into one object; split it into one object per head (paper:
    # false)
    # split_persons: true
    # Only objects wider than one person are split (m; 0 <= x <= 1000)
    # split_min_width: 0.7
    # And only those with a body's depth (walls have none) (m; 0 <= x <= 1000)
    # split_min_length: 0.1
    # Depth below the object's top where heads are looked for (m; 0 <= x <= 1000)
    # split_head_band: 0.45
    # Closest two heads (m; 0 <= x <= 1000)
    # split_head_separation: 0.3
    # How far the top heights must dip between two heads (m; 0 <= x <= 1000)
    # split_head_dip: 0.2
    # A person against a desk or beside a cart chains into one object too long for a person; an
    # object that is no person gives up the column around its top if the rest is low (paper:
    # false)
    # split_furniture: true
    # Radius of that column around the top's ground position (m; 0 <= x <= 1000)
    # furniture_column_radius: 0.35
    # How far the top must rise above the rest of the object (m; 0 <= x <= 1000)
    # furniture_rise: 0.5
  classifier:
    # Tallest person (m; 0 <= x <= 1000)
    # max_height: 2.3
    # Shortest upright person (m; 0 <= x <= 1000; paper: 0.5)
    # min_height: 1.0
    # The same for a person cut off by the field of view (m; 0 <= x <= 1000)
    # min_height_clipped: 0.5
    # Least height of a person cut off by the field of view where the beams at its range show
    # less of a person standing on the floor than min_height_clipped (a head under a narrow
    # view) (m; 0 <= x <= 1000)
    # min_height_visible: 0.12
    # Beam gaps at the object's range taken off min_height (never below min_height_clipped): a
    # far or short person's top and feet fall between beams (beam gaps; 0 <= x <= 1000)
    # height_slack_beams: 1.0
    # Widest person (arms fully extended) (m; 0 <= x <= 1000)
    # max_width: 1.8
    # The short horizontal side of a person (m; 0 <= x <= 1000)
    # max_length: 1.0
    # Width may exceed height at most by this factor (0 <= x <= 1000)
    # max_aspect: 1.2
    # Objects smaller than this vote background by shape (points; 0 <= x <= 1000000)
    # min_points: 8
    # How far a person's lowest point may float above the lowest visible floor (0 = no check):
    # lamps, shelves, treetops are no persons (m; 0 <= x <= 1000; paper: 0.0)
    # max_floor_gap: 0.6
    # Mean |n_x| or |n_y| share above this votes background (0 <= x <= 1)
    # normals_share: 0.72
    # Measure the share along the object's own wall axis (paper: false)
    # normals_rotation_invariant: true
    # With rotation invariance a coherent-normal object is a wall only if it is also flat: the
    # RMS of its voxel means off their best plane is below this and wall_flatness (0 disables
    # one) (m; 0 <= x <= 1000)
    # wall_plane_rms: 0.05
    # The same relative to the object's width (a person is ~0.03) (0 <= x <= 1000)
    # wall_flatness: 0.012
    # Run the shadow voter
    # shadow: true
    # Share of an object's azimuth span inside a closer object's shadow (0 <= x <= 1000)
    # shadow_overlap: 0.5
    # Widening of the occluder's angular span (deg; 0 <= x <= 1000)
    # shadow_margin_deg: 1.0
    # Weight of the shape vote (0 <= x <= 1000)
    # shape_weight: 1.0
    # Weight of the normals vote (0 <= x <= 1000)
    # normals_weight: 1.0
    # Weight of the shadow vote. At half, a person half hidden behind another still counts when
    # shape says person and normals do not object (the paper weighs all three alike) (0 <= x <=
    # 1000; paper: 1.0)
    # shadow_weight: 0.5
  tracker:
    # Track Threshold: consecutive person classifications to confirm (scans; 1 <= x <= 1000000)
    # confirm_hits: 3
    # Scans a tentative track may take to reach it, then dropped (scans; 1 <= x <= 1000000)
    # confirm_window: 3
    # Max inter-scan translation at 10 Hz, scaled by frame period (m; 0 < x <= 100)
    # gate_m: 0.5
    # Scans without a person match before a track is deleted (scans; 0 <= x <= 1000000)
    # max_missed: 20
    # Past states kept per track (1 <= x <= 1000000)
    # history: 30
    # Gate around the constant-velocity prediction (Alg. 3) (m; 0 <= x <= 1000)
    # recover_gate_m: 0.5
    # Sphere around each predicted centre fed to movement detection (m; 0 <= x <= 1000)
    # roi_radius_m: 0.8
    # Looser person conditions of recover by distance (Alg. 3, line 6): tallest (m; 0 <= x <=
    # 1000)
    # recover_max_height: 2.4
    # ... widest (m; 0 <= x <= 1000)
    # recover_max_width: 2.0
    # ... longest (m; 0 <= x <= 1000)
    # recover_max_length: 1.5
    # ... shortest (m; 0 <= x <= 1000)
    # recover_min_height: 0.3
    # ... fewest points (points; 0 <= x <= 1000000)
    # recover_min_points: 5
    # Where a track is expected next (thesis ch. 6 future work): shift (last shift per scan, the
    # paper), history (fit over the kept states) or kalman (constant-velocity Kalman filter,
    # best measured, tools/scenarios/RESULTS.md) (shift, history, kalman; paper: shift)
    # prediction: kalman
    # Tracks to persons: gnn (greedy nearest first, the paper) or hungarian (optimal) (gnn,
    # hungarian; paper: gnn)
    # assignment: hungarian
    # Gate scales with (missed + 1), capped at 3x (paper: false)
    # gate_grows_with_missed: true
    # A recovered object also moves the track (damped) (paper: false)
    # recover_updates_centre: true
    # A missed track hidden behind something closer does not age (paper: false)
    # coast_occluded: true
    # Scans a hidden track may coast on top of max_missed (scans; 0 <= x <= 1000000)
    # max_coast: 30
    # Time of constant velocity a prediction adds at most; 0 = no cap (s; 0 <= x <= 1000000;
    # paper: 0.0)
    # max_extrapolate_s: 2.0
    # A confirmed track missed for more scans than this is reported "coasting" (kept, but not
    # seen now) instead of "confirmed"; -1 reports every live confirmed track as confirmed
    # (scans; -1 <= x <= 1000000; paper: -1)
    # report_missed: 2
    # A missed track is reported where it is predicted to be (paper: false)
    # report_predicted: true
    # Process noise of the constant-velocity Kalman filter (m/s^2; 0 <= x <= 1000)
    # kalman_accel: 2.0
    # Measurement noise of a person centroid (m; 0 <= x <= 1000)
    # kalman_meas: 0.08
    # Re-identification: a track confirmed within revive_radius_m of where a lost track was last
    # seen, at most revive_s after it was deleted and within revive_height_m of its mean height,
    # continues the lost track's id. 0 turns it off (s; 0 <= x <= 1000000; paper: 0.0)
    # revive_s: 15.0
    # See revive_s (m; 0 <= x <= 1000)
    # revive_radius_m: 2.0
    # See revive_s; 0 = any height (m; 0 <= x <= 1000)
    # revive_height_m: 0.2
    # A confirmed track unmatched this long (hidden where the person vanished) is revived like a
    # lost one: the new track takes its id and it goes. 0 = only deleted tracks are revived (s;
    # 0 <= x <= 1000)
    # revive_stale_s: 2.0
    # Such a hidden track is revived farther than revive_radius_m when it was unseen long enough
    # for a person walking at this speed to get there (behind the occluder, they walked on)
    # (m/s; 0 <= x <= 1000)
    # revive_speed_mps: 1.2
    # A track missed last scan also matches persons near where it was last seen, not only near
    # its prediction: a hidden person may have stopped or turned back (paper: false)
    # match_last_seen: true
  # Also report tentative tracks (FrameResult::tentative)
  # report_tentative: false
  # ROIs add points in front of the background only (paper: false)
  # roi_skip_background_surface: true
  # How far a ROI point must lie in front of the background surface (m; 0 <= x <= 1000)
  # roi_surface_margin: 0.15
  # Fill FrameResult::debug (objects, voxels, votes, point labels)
  # debug: false
  level:
    # Perceive a tilted sensor's scans in the gravity-aligned frame of its estimated pitch and
    # roll (IMU, else the floor), so heights and floor contact hold
    # enabled: true
    # A smaller estimated tilt is taken as level: the scan is used as it is (deg; 0 <= x <= 90)
    # min_tilt_deg: 1.0
    # Tilt from the IMU's accelerometer, averaged while still
    # use_imu: true
    # Without IMU packets, tilt from the floor plane found in the first scan
    # use_floor: true
    # Still accelerometer samples needed for an IMU tilt (100 Hz) (samples; 1 <= x <= 1000000)
    # imu_min_samples: 5
    # Gyro magnitude under which an IMU sample counts as still (deg/s; 0 <= x <= 1000)
    # imu_still_dps: 2.0
    # Report tracks in the level frame (z up, x the sensor's x turned onto the floor, same
    # origin) instead of the sensor frame
    # level_frame_tracks: false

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
  http:
    # The live view (docs/live-view.md): a page drawing what the sensor sees, /metrics for
    # Prometheus and a WebSocket, all read-only. Empty disables; keep it on loopback and reach
    # it through an SSH tunnel or a reverse proxy with authentication.
    # listen: "127.0.0.1:7680"
    listen: ""
    # Frames a second each browser gets at most; a slow one gets fewer, never slows the daemon.
    max_fps: 10
    # Browsers at once; more are refused (HTTP 503, counted in STATUS http.refused).
    max_clients: 8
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
  mqtt:
    # Broker to publish every line to (docs/mqtt.md): "mqtt://HOST[:PORT]" (1883) or
    # "mqtts://HOST[:PORT]" (8883, TLS); empty disables. Topics PREFIX/tracks (QoS 0),
    # PREFIX/zones, PREFIX/counts, PREFIX/errors (QoS 1, queued while the broker is away),
    # PREFIX/status and PREFIX/version (retained); the will on PREFIX/status is
    # {"class":"STATUS","state":"offline"}.
    url: ""
    # mqtts: the CA certificate that signed the broker's (empty: the system's CAs).
    ca_file: ""
    # mqtts: a client certificate and its key, for brokers that require one.
    cert_file: ""
    key_file: ""
    # Empty: persontrack-SERIAL (the sensor's serial number). Unique per broker.
    client_id: ""
    # Login; empty: none. The password is the first line of password_file (mode 0600),
    # never given on the command line.
    username: ""
    password_file: ""
    # Empty: persontrack/SERIAL.
    topic_prefix: ""
    # QoS 1 lines (zone events, counts, errors) held while the broker is away; past this the
    # newest are dropped and counted (STATUS mqtt.dropped).
    queue_messages: 1000
    # Seconds between keep-alive pings; the broker publishes the will after 1.5 times this
    # without a word (at once when the connection closes).
    keepalive_s: 30
    # Reconnect backoff: the first retry after reconnect_min_s, doubling up to reconnect_max_s.
    reconnect_min_s: 0.5
    reconnect_max_s: 30.0
  # Seconds between COUNTS lines (with zones); the totals are saved and a history row written
  # this often, so a crash loses at most this much counting.
  counts_interval_s: 60.0

# The sensor's pose in the building's ("site") frame; setting any key reports tracks, zones
# and events in that frame (VERSION says "frame":"site"). A restart applies it. docs/zones.md.
# site:
#   x: 0.0          # sensor origin in the site frame, m
#   y: 0.0
#   z: 0.0          # height of the sensor origin above the site floor, m
#   yaw_deg: 0.0    # about the site's z (counter-clockwise seen from above)
#   pitch_deg: 0.0  # then about y
#   roll_deg: 0.0   # then about x

# Zones and lines (count, line, exclude) in the site frame: ZONE and COUNTS lines.
zones:
  # The zones file (docs/zones.md); empty: no zones.
  file: ""
  # Totals since the first start, kept across restarts and crashes. auto:
  # $STATE_DIRECTORY/zone-totals.json under systemd (StateDirectory=), else not kept.
  state_file: auto
  # SQLite history, a row per zone and interval (persontrack counts). auto: zone-history.sqlite
  # beside the state file.
  history_db: auto
  # Days of history kept; 0 keeps none.
  history_days: 90

log:
  # trace, debug, info, warn, error, critical or off. debug adds a line per processed scan
  # (tracks, timings) and the reasons for each reset; trace adds packet anomalies (at most a
  # few lines every 10 s each).
  level: info
