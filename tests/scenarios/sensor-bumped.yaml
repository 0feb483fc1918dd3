# Issue 20: a sensor that gets bumped. One person walks loops round the office; at 12 s the
# sensor turns 5 degrees to the left within 0.3 s and stays there. The pipeline must say the view
# moved, report no tracks while it moves, rebuild its background once the view is still and
# track the walker again; the shifted furniture must never become a "person".
# Not in tools/scenarios: the suite's targets (tools/evaluate-suite) assume a fixed sensor.
name: sensor-bumped
description: one person walks loops; at 12 s the sensor is knocked 5 degrees to the left
duration: 30
sensor:
  lidar_mode: 1024x10
  profile: LEGACY
  position: [0.6, 3.5]
  height: 1.3
  motion:
    turns:
      - {at: 12.0, over: 0.3, yaw: 5}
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
    height: 1.76
    start: [4.0, 2.5]
    heading: 0
    shirt: cotton_light
    script:
      - walk: [[5.6, 2.0], [8.5, 2.0], [8.5, 5.0], [4.0, 5.0], [4.0, 2.5],
               [5.6, 2.0], [8.5, 2.0], [8.5, 5.0], [4.0, 5.0], [4.0, 2.5],
               [5.6, 2.0], [8.5, 2.0], [8.5, 5.0], [4.0, 5.0], [4.0, 2.5]]
        speed: 1.2
