# A 1.3 m wide, 0.6 m deep, 1.9 m tall partition mid-room; the person walks behind it again
# and again, and once stands hidden behind it (issue 3, scenario 3; thesis Figure 2.6).
name: occlusion
description: a person walks behind a 1.3 m x 0.6 m obstacle repeatedly
duration: 45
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
  - {name: obstacle, at: [6.0, 3.5], size: [0.6, 1.3, 1.9], material: wood}
persons:
  - id: 1
    height: 1.75
    start: [7.5, 1.6]
    heading: 90
    script:
      - walk: [[7.5, 5.4], [7.5, 1.6], [7.5, 5.4], [4.5, 5.4], [4.5, 1.6], [7.5, 1.6],
               [7.5, 5.4], [7.5, 3.5]]
        speed: 1.0
      - stand: 3.0
      - walk: [[7.5, 1.6], [9.5, 1.6], [9.5, 5.4]]
        speed: 1.0
      - stand: 2.0
