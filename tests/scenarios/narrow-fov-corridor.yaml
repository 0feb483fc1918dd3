# Issue 14 (seed 10 of the tuning half, made by hand): an OS2-128 (22.5 degree view) 2 m high on
# a corridor's end wall. Within 10 m only the upper body of a person is inside the view (the
# head alone at 2.5 m); the floor shows only beyond 10 m as grazing lines. Not in tools/scenarios.
name: narrow-fov-corridor
description: corridor 20 x 3.3 m, OS2-128 at 2.0 m, two walkers at 2.5-17 m
duration: 20
sensor:
  metadata: builtin:OS-2-128
  lidar_mode: 1024x10
  profile: LEGACY
  position: [0.15, 1.65]
  height: 2.0
room:
  size: [20, 3.3]
  height: 3.0
objects:
  - {name: cabinet, at: [12.0, 0.3], size: [0.8, 0.5, 1.1], material: wood}
persons:
  - id: 1
    height: 1.75
    start: [2.5, 1.2]
    heading: 0
    script:
      - walk: [[16.0, 1.2], [2.5, 2.0], [12.0, 2.0]]
        speed: 1.3
  - id: 2
    height: 1.66
    start: [15.0, 2.3]
    heading: 180
    script:
      - walk: [[4.0, 2.3], [16.0, 1.4], [6.0, 1.4]]
        speed: 1.1
