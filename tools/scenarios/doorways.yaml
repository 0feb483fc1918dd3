# Zone counting (docs/zones.md): three people go in and out through the north and south
# doorways and cross the middle of the room again and again; tools/zones/doorways.zones.yaml
# holds the lines and the area scored by `persontrack eval --zones`.
name: doorways
description: three people leave and come back through both doorways, crossing mid-room often
duration: 45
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
    - {wall: south, at: 9.5, width: 1.0}
objects:
  - {name: desk-nw, at: [3.0, 6.4], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-sw, at: [3.0, 0.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-se, at: [7.0, 0.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: lockers, at: [11.7, 1.4], size: [0.5, 1.8, 1.9], material: metal}
  - {name: cabinet, at: [0.35, 6.3], size: [0.5, 0.9, 1.1], material: wood}
persons:
  - id: 1
    height: 1.80
    start: [3.0, 2.5]
    heading: 0
    shirt: cotton_light
    script:
      - walk: [[8.0, 2.5], [9.0, 5.8], [9.0, 8.2]]
        speed: 1.2
      - stand: 3.0
      - walk: [[9.0, 5.8], [4.5, 4.5], [3.0, 2.0]]
        speed: 1.2
      - stand: 1.0
      - walk: [[8.0, 3.0], [4.0, 3.0]]
        speed: 1.3
      - stand: 2.0
  - id: 2
    height: 1.64
    build: 0.9
    start: [10.5, 4.5]
    heading: 180
    shirt: cotton_dark
    trousers: cotton_dark
    script:
      - walk: [[4.5, 4.5], [4.5, 1.8], [9.5, 1.6], [9.5, -1.2]]
        speed: 1.0
      - stand: 3.0
      - walk: [[9.5, 1.6], [7.5, 3.5], [3.5, 3.8]]
        speed: 1.1
      - stand: 2.0
      - walk: [[10.0, 3.8]]
        speed: 1.1
  - id: 3
    height: 1.72
    start: [2.0, 5.2]
    heading: 0
    shirt: cotton_light
    trousers: cotton_dark
    script:
      - stand: 4.0
      - walk: [[8.0, 5.2], [8.0, 4.2], [2.5, 4.2]]
        speed: 0.9
      - stand: 2.0
      - walk: [[7.5, 5.5], [9.0, 6.0], [9.0, 8.2]]
        speed: 1.0
      - stand: 2.0
