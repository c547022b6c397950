name: trivial
description: the trivial group on the plane (use it for a part with no symmetry)
generators:
  - [[1, 0], [0, 1]]
