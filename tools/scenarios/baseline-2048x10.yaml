# The baseline scenario at 2048x10, sent with the RNG19_RFL8_SIG16_NIR16 profile: one person
# present from the start, walking round the office, leaving through the north doorway for
# about 7 s and coming back.
name: baseline-2048x10
description: one person walks, leaves the view through the doorway for ~7 s, returns
duration: 40
sensor:
  lidar_mode: 2048x10
  profile: RNG19_RFL8_SIG16_NIR16
  position: [0.6, 3.5]
  height: 1.3
room:
  size: [12, 7]
  height: 2.8
  doorways:
    - {wall: north, at: 9.0, width: 1.0}
objects:
  - {name: desk-nw, at: [3.0, 6.4], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-n, at: [5.0, 6.4], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-sw, at: [3.0, 0.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-s, at: [5.0, 0.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-se, at: [7.5, 0.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: lockers, at: [11.7, 1.4], size: [0.5, 1.8, 1.9], material: metal}
  - {name: pillar, type: cylinder, at: [10.6, 5.9], radius: 0.25, height: 2.8, material: wall}
  - {name: cabinet, at: [0.35, 6.3], size: [0.5, 0.9, 1.1], material: wood}
  - {name: plant, type: cylinder, at: [1.3, 6.5], radius: 0.25, height: 1.0, material: plastic}
persons:
  - id: 1
    height: 1.78
    start: [3.0, 2.0]
    heading: 0
    shirt: cotton_light
    script:
      - walk: [[9.0, 2.0], [9.0, 5.0], [4.0, 5.0], [4.0, 3.0], [8.5, 3.5], [9.0, 6.5],
               [9.0, 7.8], [8.0, 8.0]]
        speed: 1.2
      - stand: 1.5
      - walk: [[9.0, 7.8], [9.0, 6.0], [5.0, 4.0], [3.0, 2.5]]
        speed: 1.2
      - stand: 3.0
