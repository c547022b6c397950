name: Fy
description: reflection across the Y axis, (x, y) -> (-x, y)
generators:
  - [[-1, 0], [0, 1]]
