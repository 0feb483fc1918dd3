# The realism test's scene (tests/sim/test_realism.cpp): an open-plan hall 30 m long, so the
# statistics have surfaces in every range band, with the dark and retro-reflective things real
# scans hold (black chairs and clothing, an exit sign, a safety vest's stripes as a panel).
name: realism-hall
description: open-plan hall with dark chairs, an exit sign and three persons, ouster sensor model
duration: 1
sensor:
  model: ouster
  lidar_mode: 1024x10
  profile: RNG19_RFL8_SIG16_NIR16
  position: [2.0, 5.0]
  height: 1.3
room:
  size: [30, 10]
  height: 3.2
  floor_material: carpet
  wall_material: concrete
  doorways:
    - {wall: north, at: 20.0, width: 1.0}
materials:
  concrete: {reflectivity: 0.45, ambient: 0.3}
objects:
  - {name: desk-1, at: [5.0, 8.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-2, at: [9.0, 8.6], size: [1.6, 0.8, 0.75], material: wood}
  - {name: desk-3, at: [14.0, 1.4], size: [1.6, 0.8, 0.75], material: wood}
  - {name: chair-1, at: [5.0, 7.8], size: [0.5, 0.5, 1.0], material: plastic_black}
  - {name: chair-2, at: [9.0, 7.8], size: [0.5, 0.5, 1.0], material: plastic_black}
  - {name: chair-3, at: [14.0, 2.2], size: [0.5, 0.5, 1.0], material: plastic_black}
  - {name: lockers, at: [29.7, 3.0], size: [0.5, 1.8, 1.9], material: metal}
  - {name: pillar, type: cylinder, at: [18.0, 6.0], radius: 0.3, height: 3.2, material: wall}
  - {name: exit-sign, at: [29.9, 7.0], z: 2.2, size: [0.1, 0.6, 0.3], material: retro_sign}
  - {name: vest-panel, at: [8.0, 0.1], z: 1.0, size: [0.1, 0.8, 0.15], material: retro_tape}
  - {name: hazard-tape, at: [4.0, 9.9], z: 0.9, size: [2.0, 0.1, 0.2], material: retro_tape}
  - {name: column-band, type: cylinder, at: [18.0, 6.0], z: 1.0, radius: 0.32, height: 0.15, material: retro_tape}
  - {name: bollard-band, type: cylinder, at: [4.5, 6.5], z: 0.5, radius: 0.08, height: 0.5, material: retro_tape}
  - {name: bollard, type: cylinder, at: [4.5, 6.5], radius: 0.07, height: 1.0, material: plastic}
  - {name: fire-sign, at: [0.1, 2.0], z: 1.6, size: [0.1, 0.4, 0.4], material: retro_sign}
  - {name: cabinet, at: [0.35, 8.3], size: [0.5, 0.9, 1.1], material: wood}
  - {name: bin, type: cylinder, at: [6.0, 2.0], radius: 0.2, height: 0.6, material: plastic_black}
persons:
  - id: 1
    height: 1.78
    start: [4.0, 3.0]
    heading: 0
    shirt: cotton_black
    trousers: denim
    script:
      - walk: [[8.0, 3.0]]
        speed: 1.2
  - id: 2
    height: 1.65
    start: [10.0, 6.0]
    heading: 180
    shirt: cotton_light
    trousers: cotton_black
    script:
      - stand: 1.0
  - id: 3
    height: 1.80
    start: [20.0, 4.0]
    heading: 90
    shirt: cotton_dark
    script:
      - walk: [[20.0, 7.0]]
        speed: 1.0
