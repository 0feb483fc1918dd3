# Two sensors at the ends of a 16 m room, each seeing 9.5 m (max_range): views overlap from
# x 6.5 to 9.5. Person 1 walks from A's end to B's (a handover); person 2 paces in the overlap,
# seen by both all along. tests/fusion/test_fuse_broker.cpp runs a daemon per sensor on it.
name: fuse-handover
description: two sensors, one handover, one person in the overlap
duration: 18
sensors:
  - {prod_sn: "992101000601", lidar_mode: 512x10, position: [0.6, 3.0], height: 1.3, yaw: 0,
     max_range: 9.5}
  - {prod_sn: "992101000602", lidar_mode: 512x10, position: [15.4, 3.0], height: 1.3, yaw: 180,
     max_range: 9.5, time_start: 4000, clock_offset: 0.29, frame_id_start: 900, init_id: 7340040}
room:
  size: [16, 6]
  height: 3.0
persons:
  - id: 1
    height: 1.78
    start: [2.5, 2.0]
    heading: 0
    appear: 1.0
    script:
      - walk: [[13.5, 2.0]]
        speed: 1.2
      - stand: 7.0
  - id: 2
    height: 1.70
    start: [7.2, 4.3]
    heading: 0
    appear: 1.0
    shirt: cotton_light
    script:
      - walk: [[8.8, 4.3], [7.2, 4.3], [8.8, 4.3], [7.2, 4.3], [8.8, 4.3]]
        speed: 0.8
