name: seed
bounds: [0, 0, 6, 4]
walls:
  - [0, 0, 6, 0]
  - [6, 0, 6, 4]
  - [6, 4, 0, 4]
  - [0, 4, 0, 0]
landmarks:
  - {id: 0, position: [3, 2, 0.5]}
robots:
  starts:
    - [1, 1, 0]
