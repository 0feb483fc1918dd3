# Issue 14: person-sized static things present at start-up (a coat stand, a plant, a sign, as
# `sim --random` draws them) beside a person who stands from start-up for 8 s and then walks.
# The things must not stay confirmed persons; the person must be tracked while standing and
# walking. Not in tools/scenarios: the suite is the hand-made office.
name: startup-still-things
description: office, coat stand, plant and sign from start-up, a person standing 8 s then walking
duration: 35
sensor:
  lidar_mode: 1024x10
  profile: LEGACY
  position: [0.6, 3.5]
  height: 1.3
room:
  size: [12, 7]
  height: 2.8
objects:
  - {name: coat-stand, type: cylinder, at: [2.6, 4.6], radius: 0.22, height: 1.85, material: wood}
  - {name: plant, type: cylinder, at: [3.4, 1.6], radius: 0.3, height: 1.6, material: plastic}
  - {name: sign, at: [6.5, 5.6], size: [0.6, 0.3, 1.7], material: metal}
  - {name: desk, at: [8.0, 0.6], size: [1.6, 0.8, 0.75], material: wood}
persons:
  - id: 1
    height: 1.74
    start: [5.0, 3.0]
    heading: 0
    script:
      - wait_until: 8.0
      - walk: [[9.0, 3.0], [9.0, 5.0], [5.0, 4.2], [4.5, 2.6], [9.5, 2.4], [9.5, 4.5], [5.0, 3.5]]
        speed: 1.0
