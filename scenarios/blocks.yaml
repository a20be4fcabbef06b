# Six solid 10 m x 10 m blocks in a 38 m x 26 m box, leaving 2 m corridors (the layout of the
# original tool's scene1, reference 1.7). About 290 landmarks on the walls at camera height.
name: blocks
bounds: [0, 0, 38, 26]
walls:
  - [0, 0, 38, 0]
  - [38, 0, 38, 26]
  - [38, 26, 0, 26]
  - [0, 26, 0, 0]
polygons:
  - [[2, 2], [12, 2], [12, 12], [2, 12]]
  - [[14, 2], [24, 2], [24, 12], [14, 12]]
  - [[26, 2], [36, 2], [36, 12], [26, 12]]
  - [[2, 14], [12, 14], [12, 24], [2, 24]]
  - [[14, 14], [24, 14], [24, 24], [14, 24]]
  - [[26, 14], [36, 14], [36, 24], [26, 24]]
landmarks:
  generate: {spacing: 1.27, height: 1.0, jitter: 0.0, seed: 1, offset: 0.05}
robots:
  starts:
    - [1, 1, 0]
    - [2, 1, 0]
    - [3, 1, 0]
    - [4, 1, 0]
    - [5, 1, 0]
