# A quick 12 m x 10 m world: an open hall on the left (with one solid box) and two rooms on the
# right, joined by 1.6 m doors. Meant for fast tests and 1-3 robot trials.
name: small
bounds: [0, 0, 12, 10]
walls:
  # outer box on the bounds
  - [0, 0, 12, 0]
  - [12, 0, 12, 10]
  - [12, 10, 0, 10]
  - [0, 10, 0, 0]
  # x = 6 divides the hall from the rooms; doors at y 1.8-3.4 and 6.6-8.2
  - [6, 0, 6, 1.8]
  - [6, 3.4, 6, 6.6]
  - [6, 8.2, 6, 10]
  # y = 5 divides the two rooms; door at x 8.6-10.2
  - [6, 5, 8.6, 5]
  - [10.2, 5, 12, 5]
polygons:
  # a solid box in the hall
  - [[2, 6.5], [3.5, 6.5], [3.5, 8], [2, 8]]
landmarks:
  generate: {spacing: 1.0, height: 1.0, jitter: 0.0, seed: 1, offset: 0.05}
robots:
  # in the open hall, 1 m apart and at least 1.5 m from every wall
  starts:
    - [1.5, 2.5, 0]
    - [2.5, 2.5, 0]
    - [3.5, 2.5, 0]
    - [4.5, 2.5, 0]
    - [1.5, 3.5, 0]
