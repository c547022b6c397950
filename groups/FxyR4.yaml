name: FxyR4
description: R4 with both axis reflections, the dihedral group of order 8
generators:
  - [[cos(2*pi/4), -sin(2*pi/4)], [sin(2*pi/4), cos(2*pi/4)]]
  - [[1, 0], [0, -1]]
  - [[-1, 0], [0, 1]]
