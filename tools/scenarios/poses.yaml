# One person in the middle of the office: crouching to tie shoes, jumping jacks, stretching
# in all directions, picking a box up on one side and putting it down on the other, a few
# jumps and sitting down (issue 3, scenario 2).
name: poses
description: crouch, jumping jacks, stretches, pick and place a box, jumps, sit
duration: 52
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
props:
  - {name: box1, at: [4.5, 1.85], size: [0.4, 0.3, 0.3], material: cardboard}
persons:
  - id: 1
    height: 1.72
    start: [7.5, 3.0]
    heading: 180
    shirt: cotton_dark
    script:
      - walk: [[5.0, 3.5]]
        speed: 1.0
      - turn: 180
      - crouch: 4.0
      - stand: 1.0
      - jumping_jacks: 6.0
      - stand: 1.0
      - stretch: all
        duration: 10.0
      - walk: [[4.5, 2.3]]
        speed: 0.8
      - turn: -90
      - pick: box1
      - walk: [[4.5, 4.6]]
        speed: 0.8
      - turn: 90
      - place: box1
      - walk: [[6.0, 3.5]]
        speed: 0.8
      - turn: 180
      - jump: 3
      - sit: 4.0
      - stand: 2.0
