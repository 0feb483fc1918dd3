# A wall from the south side to the middle of the room, 6 m in front of sensor A: A sees past
# it only in the north half. Sensor B, at the far end, sees the south half behind the wall.
# People walk in and out of A's shadow.
name: wall-half
description: a wall blocks half of one sensor's view; a second sensor sees behind it
duration: 40
sensors:
  - prod_sn: "992101000501"
    position: [1.0, 6.0]
    height: 1.3
    yaw: 0
  - prod_sn: "992101000502"
    position: [19.0, 3.0]
    height: 1.3
    yaw: 180
    time_start: 300
    clock_offset: 0.12
    init_id: 7340038
room:
  size: [20, 12]
  height: 3.0
objects:
  - {name: wall, at: [7.0, 3.0], size: [0.3, 6.0, 2.8], material: wall}
persons:
  - id: 1
    height: 1.75
    start: [3.0, 9.0]
    heading: 0
    script:
      - walk: [[12.0, 9.0], [12.0, 2.0], [9.0, 2.0], [9.0, 4.5], [14.0, 4.5], [14.0, 9.5],
               [4.0, 9.5]]
        speed: 1.1
  - id: 2
    height: 1.68
    build: 0.95
    start: [10.0, 1.5]
    heading: 0
    shirt: cotton_light
    script:
      - walk: [[16.0, 1.5], [16.0, 5.0], [10.0, 5.0], [10.0, 8.0], [5.0, 8.0], [10.0, 7.5],
               [10.0, 1.5]]
        speed: 0.9
