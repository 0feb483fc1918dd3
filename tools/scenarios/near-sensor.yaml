# A person passing 0.8-1.5 m from the sensor, cropped by the 33-degree vertical field of view
# (issue 3, scenario 6).
name: near-sensor
description: a person passes and stands 0.9-1.5 m from the sensor
duration: 35
sensor:
  lidar_mode: 1024x10
  profile: LEGACY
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
    height: 1.80
    start: [5.0, 1.6]
    heading: 180
    script:
      - walk: [[1.6, 2.2], [1.6, 4.8], [4.5, 5.5], [4.5, 1.6], [2.0, 1.9], [2.0, 5.0],
               [3.0, 5.4]]
        speed: 1.0
      - walk: [[1.8, 3.5]]
        speed: 0.8
      - turn: 180
      - stand: 3.0
      - walk: [[1.45, 2.3], [3.0, 1.6], [6.0, 2.5]]
        speed: 0.9
      - stand: 2.0
