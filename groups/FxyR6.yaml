name: FxyR6
description: R6 with both axis reflections, the dihedral group of order 12
generators:
  - [[cos(2*pi/6), -sin(2*pi/6)], [sin(2*pi/6), cos(2*pi/6)]]
  - [[1, 0], [0, -1]]
  - [[-1, 0], [0, 1]]
