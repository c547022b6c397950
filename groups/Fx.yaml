name: Fx
description: reflection across the X axis, (x, y) -> (x, -y)
generators:
  - [[1, 0], [0, -1]]
