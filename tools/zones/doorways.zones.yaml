# Zones of tools/scenarios/doorways.yaml in the room's frame: the sensor sits at (0.6, 3.5),
# 1.3 m up, looking along +x (persontrackd: site.x=0.6, site.y=3.5, site.z=1.3; eval --site
# 0.6,3.5,1.3 for sensor-frame tracks from `persontrack replay`).
hysteresis_m: 0.3
zones:
  # Across the room at x=6.5, drawn southwards: in = from west to east (right to left).
  - name: mid
    kind: line
    line: [[6.5, 7.0], [6.5, 0.0]]
  # 1 m inside the north doorway, drawn westwards: in = from the corridor into the room. A
  # line must lie where the sensor sees people on both sides: one in the doorway itself (y=6.6)
  # misses who comes back in, whose track is confirmed only after it (docs/zones.md).
  - name: north-door
    kind: line
    line: [[10.5, 6.0], [7.5, 6.0]]
  # 1 m inside the south doorway, drawn eastwards: in = into the room.
  - name: south-door
    kind: line
    line: [[8.5, 1.0], [10.5, 1.0]]
  # The east half of the room, its edges where the sensor sees them (not on the walls: who
  # leaves through a doorway must be seen crossing the edge): entries, exits, occupancy, dwell.
  - name: east
    kind: count
    polygon: [[6.5, 0.8], [11.4, 0.8], [11.4, 6.2], [6.5, 6.2]]
