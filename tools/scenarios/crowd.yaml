# Eight people walking at once, two pairs side by side (issue 3, scenario 7).
name: crowd
description: 8 people walking at once, some in pairs side by side
duration: 40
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
    height: 1.78
    build: 1.0
    start: [2.5, 2.0]
    shirt: cotton_light
    script:
      - walk: [[10.0, 2.0], [2.5, 2.0], [10.0, 2.0], [10.0, 2.0], [2.5, 2.0], [10.0, 2.0]]
        speed: 1.1
  - id: 2
    height: 1.65
    build: 0.9
    start: [2.5, 2.6]
    shirt: cotton_dark
    script:
      - walk: [[10.0, 2.6], [2.5, 2.6], [10.0, 2.6], [10.0, 2.6], [2.5, 2.6], [10.0, 2.6]]
        speed: 1.1
  - id: 3
    height: 1.85
    build: 1.1
    start: [10.0, 5.0]
    shirt: denim
    script:
      - walk: [[2.5, 5.0], [10.0, 5.0], [2.5, 5.0], [2.5, 5.0], [10.0, 5.0], [2.5, 5.0]]
        speed: 1.0
  - id: 4
    height: 1.58
    build: 0.85
    start: [10.0, 5.6]
    shirt: cotton_light
    script:
      - walk: [[2.5, 5.6], [10.0, 5.6], [2.5, 5.6], [2.5, 5.6], [10.0, 5.6], [2.5, 5.6]]
        speed: 1.0
  - id: 5
    height: 1.72
    build: 1.0
    start: [6.0, 1.5]
    shirt: cotton_dark
    script:
      - walk: [[6.0, 5.5], [8.5, 5.5], [8.5, 1.5], [6.0, 1.5], [6.0, 5.5], [8.5, 5.5], [6.0, 5.5], [8.5, 5.5], [8.5, 1.5], [6.0, 1.5], [6.0, 5.5], [8.5, 5.5]]
        speed: 1.2
  - id: 6
    height: 1.9
    build: 1.2
    start: [11.0, 3.0]
    shirt: cotton_light
    script:
      - walk: [[9.0, 4.0], [11.0, 5.0], [9.0, 3.0], [11.0, 3.0], [9.0, 4.0], [11.0, 5.0], [9.0, 4.0], [11.0, 5.0], [9.0, 3.0], [11.0, 3.0], [9.0, 4.0], [11.0, 5.0]]
        speed: 0.8
  - id: 7
    height: 1.68
    build: 0.95
    start: [3.5, 3.8]
    shirt: denim
    script:
      - walk: [[7.0, 3.8], [7.0, 3.2], [3.5, 3.2], [3.5, 3.8], [7.0, 3.8], [7.0, 3.2], [3.5, 3.2], [7.0, 3.8], [7.0, 3.2], [3.5, 3.2], [3.5, 3.8], [7.0, 3.8], [7.0, 3.2], [3.5, 3.2]]
        speed: 0.9
  - id: 8
    height: 1.75
    build: 1.0
    start: [3.5, 4.4]
    shirt: cotton_dark
    script:
      - walk: [[7.0, 4.4], [7.0, 4.4], [3.5, 4.4], [7.0, 4.4], [3.5, 4.4], [7.0, 4.4], [7.0, 4.4], [3.5, 4.4], [7.0, 4.4], [3.5, 4.4]]
        speed: 0.9
