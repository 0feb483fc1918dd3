# Issue 14 (tilt): the suite's office with the sensor high on the west wall, pitched 20 degrees
# down, as installers mount it to see the whole floor. Two persons walk loops; the pipeline must
# level its view (IMU, else the floor) so heights and floor contact hold. Not in tools/scenarios:
# the suite is the level mount.
name: tilt-office-pitch20
description: office, OS1-32 at 2.8 m pitched 20 degrees down, two walkers
duration: 20
sensor:
  lidar_mode: 1024x10
  profile: LEGACY
  position: [0.6, 3.5]
  height: 2.8
  pitch: 20
room:
  size: [12, 7]
  height: 3.2
  doorways:
    - {wall: north, at: 9.0, width: 1.0}
objects:
  - {name: desk-nw, at: [3.0, 6.4], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-n, at: [5.0, 6.4], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-sw, at: [3.0, 0.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-s, at: [5.0, 0.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-se, at: [7.5, 0.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: lockers, at: [11.7, 1.4], size: [0.5, 1.8, 1.9], material: metal}
  - {name: pillar, type: cylinder, at: [10.6, 5.9], radius: 0.25, height: 3.2, material: wall}
  - {name: cabinet, at: [0.35, 6.3], size: [0.5, 0.9, 1.1], material: wood}
  - {name: plant, type: cylinder, at: [1.3, 6.5], radius: 0.25, height: 1.0, material: plastic}
persons:
  - id: 1
    height: 1.78
    start: [3.0, 2.0]
    heading: 0
    shirt: cotton_light
    script:
      - walk: [[9.0, 2.0], [9.0, 5.0], [4.0, 5.0], [4.0, 2.0], [9.0, 2.0], [9.0, 5.0]]
        speed: 1.2
  - id: 2
    height: 1.62
    start: [8.0, 4.0]
    heading: 180
    shirt: cotton_dark
    script:
      - walk: [[5.0, 4.0], [5.0, 2.8], [10.0, 2.8], [10.0, 4.5], [6.0, 4.5], [6.0, 3.2]]
        speed: 1.0
