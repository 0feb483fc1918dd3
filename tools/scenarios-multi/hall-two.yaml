# Two sensors facing each other across a 30 m hall: each sees its own half well and the middle
# thinly, so everyone who walks the hall's length is handed from one view to the other.
name: hall-two
description: two sensors face each other across a 30 m hall; three people walk its length
duration: 40
sensors:
  - prod_sn: "992101000301"
    position: [0.6, 5.0]
    height: 1.3
    yaw: 0
  - prod_sn: "992101000302"
    position: [29.4, 5.0]
    height: 1.3
    yaw: 180
    time_start: 5000        # its own oscillator: another clock ...
    clock_offset: 0.37      # ... off by a fraction of a frame too
    frame_id_start: 30000
    init_id: 7340034
room:
  size: [30, 10]
  height: 3.5
objects:
  - {name: pillar-w, type: cylinder, at: [10.0, 8.5], radius: 0.3, height: 3.5, material: wall}
  - {name: pillar-e, type: cylinder, at: [20.0, 1.5], radius: 0.3, height: 3.5, material: wall}
  - {name: bench, at: [15.0, 9.4], size: [3.0, 0.5, 0.45], material: wood}
persons:
  - id: 1
    height: 1.78
    start: [3.0, 3.0]
    heading: 0
    script:
      - walk: [[27.0, 3.0]]
        speed: 1.3
      - stand: 2.0
      - walk: [[3.0, 3.5]]
        speed: 1.3
  - id: 2
    height: 1.65
    build: 0.9
    start: [27.0, 7.0]
    heading: 180
    shirt: cotton_light
    script:
      - walk: [[3.0, 7.0]]
        speed: 1.1
      - stand: 2.0
      - walk: [[16.0, 6.5]]
        speed: 1.1
  - id: 3
    height: 1.85
    start: [12.0, 5.0]
    heading: 0
    appear: 4
    shirt: cotton_dark
    script:
      - walk: [[19.0, 5.0], [19.0, 8.0], [11.0, 8.0], [11.0, 2.0], [21.0, 2.0]]
        speed: 1.0
