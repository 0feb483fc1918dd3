# A cart rolls across the room with nobody visible behind it, then a person comes in
# (issue 3, scenario 9).
name: non-person
description: a cart crosses the room with no person visible, then a person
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
movers:
  - id: 101
    kind: cart
    path: [[2.5, 2.0], [10.0, 4.5], [10.0, 5.2]]
    speed: 0.6
    start_time: 2.0
  - id: 102
    kind: chair
    path: [[6.5, 5.7], [6.2, 4.6]]
    speed: 0.4
    start_time: 9.0
persons:
  - id: 1
    height: 1.76
    start: [9.0, 7.9]
    heading: -90
    appear: 20.0
    script:
      - walk: [[9.0, 6.0], [5.0, 3.5], [3.0, 4.5], [6.0, 2.5]]
        speed: 1.1
      - stand: 2.0
