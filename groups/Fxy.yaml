name: Fxy
description: both axis reflections (Fx*Fy), order 4; contains the rotation by 180 degrees
generators:
  - [[1, 0], [0, -1]]
  - [[-1, 0], [0, 1]]
