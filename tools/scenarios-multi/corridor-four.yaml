# Four sensors along a 60 m corridor, 15 m apart, each seeing 9.5 m either way (max_range):
# neighbouring views overlap by 4 m. People walk the whole corridor: three handovers each.
name: corridor-four
description: four sensors along a 60 m corridor with 4 m overlaps; people walk its length
duration: 50
sensors:
  - {prod_sn: "992101000401", position: [7.5, 2.0], height: 1.3, yaw: 0, max_range: 9.5}
  - {prod_sn: "992101000402", position: [22.5, 2.0], height: 1.3, yaw: 0, max_range: 9.5,
     time_start: 2000, clock_offset: -0.41, frame_id_start: 1200, init_id: 7340035}
  - {prod_sn: "992101000403", position: [37.5, 2.0], height: 1.3, yaw: 0, max_range: 9.5,
     time_start: 70, clock_offset: 0.023, frame_id_start: 65000, init_id: 7340036}
  - {prod_sn: "992101000404", position: [52.5, 2.0], height: 1.3, yaw: 0, max_range: 9.5,
     time_start: 9000, clock_offset: 1.7, frame_id_start: 17, init_id: 7340037}
room:
  size: [60, 4]
  height: 3.0
objects:
  - {name: bench-1, at: [15.0, 3.7], size: [2.0, 0.5, 0.45], material: wood}
  - {name: bench-2, at: [45.0, 0.3], size: [2.0, 0.5, 0.45], material: wood}
persons:
  - id: 1
    height: 1.76
    start: [1.5, 1.2]
    heading: 0
    script:
      - walk: [[58.5, 1.2]]
        speed: 1.3
  - id: 2
    height: 1.62
    build: 0.9
    start: [58.5, 2.8]
    heading: 180
    appear: 2
    shirt: cotton_light
    script:
      - walk: [[1.5, 2.8]]
        speed: 1.25
  - id: 3
    height: 1.85
    start: [18.0, 2.0]
    heading: 0
    appear: 5
    shirt: cotton_dark
    script:
      - walk: [[42.0, 2.0], [20.0, 1.5]]
        speed: 1.1
