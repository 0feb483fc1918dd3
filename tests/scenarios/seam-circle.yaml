# Issue 14: objects across the range image's first and last column are one object. The sensor
# stands mid-room; one person walks an octagon 3 m around it, so once a loop they cross the
# azimuth where the destaggered image begins and ends. One object, one track id all the way.
name: seam-circle
description: one person circles the sensor at 3 m, crossing the image seam every loop
duration: 20
sensor:
  lidar_mode: 1024x10
  profile: LEGACY
  position: [5.0, 5.0]
  height: 1.3
room:
  size: [10, 10]
  height: 2.8
persons:
  - id: 1
    height: 1.75
    start: [8.0, 5.0]
    heading: 90
    shirt: cotton_light
    script:
      - walk: [[7.12, 7.12], [5.0, 8.0], [2.88, 7.12], [2.0, 5.0], [2.88, 2.88], [5.0, 2.0],
               [7.12, 2.88], [8.0, 5.0], [7.12, 7.12], [5.0, 8.0], [2.88, 7.12], [2.0, 5.0],
               [2.88, 2.88], [5.0, 2.0], [7.12, 2.88], [8.0, 5.0]]
        speed: 1.3
