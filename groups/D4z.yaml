name: D4z
description: the square's dihedral group acting on 3-D space about the z axis (z fixed)
generators:
  - [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
  - [[1, 0, 0], [0, -1, 0], [0, 0, 1]]
