# Two people crossing and occluding each other; each leaves the view once for more than
# 2 s, one through the north doorway, one through the south doorway (issue 3, scenario 4).
name: two-persons
description: two people cross and occlude each other, each leaves the view once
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
    - {wall: south, at: 9.5, width: 1.0}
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
    start: [3.0, 2.5]
    heading: 0
    shirt: cotton_light
    script:
      - walk: [[10.0, 2.5], [3.0, 2.5], [9.0, 6.5], [9.0, 7.8], [7.0, 8.1]]
        speed: 1.2
      - stand: 3.0
      - walk: [[9.0, 7.8], [9.0, 6.0], [6.0, 4.0], [3.0, 3.0]]
        speed: 1.2
      - stand: 2.0
  - id: 2
    height: 1.62
    build: 0.9
    start: [5.0, 6.0]
    heading: -90
    shirt: cotton_dark
    trousers: cotton_dark
    script:
      - walk: [[5.0, 1.3], [9.5, 1.2], [9.5, -0.8], [11.0, -1.0]]
        speed: 0.9
      - stand: 3.0
      - walk: [[9.5, -0.8], [9.5, 1.5], [5.0, 3.0], [5.0, 5.5], [8.0, 5.0]]
        speed: 1.0
      - stand: 2.0
