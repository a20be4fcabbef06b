# Rooms, corridors and a central hall in a 38 m x 26 m box, in the spirit of the original tool's
# scene2 (reference 1.7). The six 10 m x 10 m blocks of `blocks` become: two rooms (bottom left),
# a solid slab with two rooms above it (bottom middle), a solid block (bottom right), four small
# solid blocks (top left), a hall with three pillars (centre, doors at y 18-20) and three rooms
# (top right). Corridors between blocks are 2 m wide; every door is at least 1.5 m wide.
name: rooms
bounds: [0, 0, 38, 26]
walls:
  # outer box
  - [0, 0, 38, 0]
  - [38, 0, 38, 26]
  - [38, 26, 0, 26]
  - [0, 26, 0, 0]
  # bottom left (2-12, 2-12): rooms A1 (x 2-7) and A2 (x 7-12)
  - [2, 2, 4, 2]          # door x 4-5.5 into A1
  - [5.5, 2, 9, 2]        # door x 9-10.5 into A2
  - [10.5, 2, 12, 2]
  - [2, 12, 12, 12]
  - [2, 2, 2, 12]
  - [12, 2, 12, 6]        # door y 6-7.6 from A2 to the corridor
  - [12, 7.6, 12, 12]
  - [7, 2, 7, 5]          # door y 5-6.6 between A1 and A2
  - [7, 6.6, 7, 12]
  # bottom middle (14-24, 6-12), above the slab: rooms B1 (x 14-19) and B2 (x 19-24)
  - [14, 6, 14, 8]        # door y 8-9.6 into B1
  - [14, 9.6, 14, 12]
  - [14, 12, 20, 12]      # door x 20-21.6 into B2
  - [21.6, 12, 24, 12]
  - [24, 6, 24, 12]
  - [19, 6, 19, 8.5]      # door y 8.5-10.1 between B1 and B2
  - [19, 10.1, 19, 12]
  # central hall (14-24, 14-24), 2 m doors at y 18-20 on both sides
  - [14, 14, 24, 14]
  - [14, 24, 24, 24]
  - [14, 14, 14, 18]
  - [14, 20, 14, 24]
  - [24, 14, 24, 18]
  - [24, 20, 24, 24]
  # top right (26-36, 14-24): room F1 (x 26-31), F2 (x 31-36, y 14-19), F3 (x 31-36, y 19-24)
  - [26, 14, 26, 18]      # door y 18-20 into F1, in line with the hall's
  - [26, 20, 26, 24]
  - [26, 14, 33, 14]      # door x 33-34.6 into F2
  - [34.6, 14, 36, 14]
  - [26, 24, 33, 24]      # door x 33-34.6 into F3
  - [34.6, 24, 36, 24]
  - [36, 14, 36, 24]
  - [31, 14, 31, 16]      # doors y 16-17.6 into F2 and y 21-22.6 into F3
  - [31, 17.6, 31, 21]
  - [31, 22.6, 31, 24]
  - [31, 19, 36, 19]
polygons:
  # bottom middle slab under rooms B1 and B2
  - [[14, 2], [24, 2], [24, 6], [14, 6]]
  # bottom right block
  - [[26, 2], [36, 2], [36, 12], [26, 12]]
  # top left: four 4 m blocks with 2 m gaps
  - [[2, 14], [6, 14], [6, 18], [2, 18]]
  - [[8, 14], [12, 14], [12, 18], [8, 18]]
  - [[2, 20], [6, 20], [6, 24], [2, 24]]
  - [[8, 20], [12, 20], [12, 24], [8, 24]]
  # three 1 m pillars in the hall
  - [[16.5, 16.5], [17.5, 16.5], [17.5, 17.5], [16.5, 17.5]]
  - [[18.5, 20.5], [19.5, 20.5], [19.5, 21.5], [18.5, 21.5]]
  - [[20.5, 16.5], [21.5, 16.5], [21.5, 17.5], [20.5, 17.5]]
landmarks:
  generate: {spacing: 0.93, height: 1.0, jitter: 0.0, seed: 1, offset: 0.05}
robots:
  # along the bottom corridor
  starts:
    - [1, 1, 0]
    - [3, 1, 0]
    - [10, 1, 0]
    - [12, 1, 0]
    - [14, 1, 0]
