# Issue 14 (tilt): the measured failure, a 24 x 16 m hall with the sensor 2.8 m high on the west
# wall, pitched 12 degrees down (recall 51 % before the pipeline levelled its view). Four persons
# walk at 3-20 m; pillars and shelving stand about.
name: tilt-hall-pitch12
description: 24 x 16 m hall, OS1-32 at 2.8 m pitched 12 degrees down, four walkers at 3-20 m
duration: 20
sensor:
  lidar_mode: 1024x10
  profile: LEGACY
  position: [0.5, 8.0]
  height: 2.8
  pitch: 12
room:
  size: [24, 16]
  height: 5.0
  floor_material: floor
objects:
  - {name: pillar-1, type: cylinder, at: [8.0, 4.0], radius: 0.3, height: 5.0, material: wall}
  - {name: pillar-2, type: cylinder, at: [8.0, 12.0], radius: 0.3, height: 5.0, material: wall}
  - {name: pillar-3, type: cylinder, at: [16.0, 4.0], radius: 0.3, height: 5.0, material: wall}
  - {name: pillar-4, type: cylinder, at: [16.0, 12.0], radius: 0.3, height: 5.0, material: wall}
  - {name: shelf-1, at: [12.0, 15.3], size: [4.0, 0.6, 2.0], material: metal}
  - {name: shelf-2, at: [20.0, 0.7], size: [4.0, 0.6, 2.0], material: metal}
  - {name: crate, at: [5.0, 2.0], size: [1.0, 1.0, 0.8], material: wood}
  - {name: sign, at: [14.0, 8.0], size: [0.5, 0.1, 1.6], material: plastic}
persons:
  - id: 1
    height: 1.80
    start: [4.0, 6.0]
    heading: 0
    shirt: cotton_light
    script:
      - walk: [[12.0, 6.0], [12.0, 10.0], [4.0, 10.0], [4.0, 6.0], [12.0, 6.0]]
        speed: 1.2
  - id: 2
    height: 1.65
    start: [20.0, 10.0]
    heading: 180
    shirt: cotton_dark
    script:
      - walk: [[14.0, 13.0], [10.0, 9.0], [18.0, 5.0], [21.0, 9.0], [14.0, 13.0]]
        speed: 1.0
  - id: 3
    height: 1.72
    start: [6.0, 13.0]
    heading: 0
    shirt: denim
    script:
      - walk: [[18.0, 13.5], [6.0, 13.5], [18.0, 13.5]]
        speed: 1.3
  - id: 4
    height: 1.90
    start: [22.0, 3.0]
    heading: 180
    shirt: cotton_light
    script:
      - walk: [[10.0, 2.5], [22.0, 3.0], [10.0, 2.5]]
        speed: 1.1
