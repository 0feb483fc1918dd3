# Zones for the bundled demo capture (tools/demo), in the office's frame: the sensor at
# (0.6, 3.5), 1.3 m up, looking along +x (site.x=0.6, site.y=3.5, site.z=1.3). The walker
# comes from the north desks, crosses the aisle southwards and walks into the south area.
hysteresis_m: 0.3
zones:
  # Drawn eastwards: in = from south to north (right to left), out = southwards.
  - name: aisle
    kind: line
    line: [[3.0, 3.8], [8.0, 3.8]]
  - name: south-desks
    kind: count
    polygon: [[4.0, 0.8], [9.0, 0.8], [9.0, 3.0], [4.0, 3.0]]
