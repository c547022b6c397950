name: FyR3
description: R3 with the reflection x -> -x (the paper's name); symmetric for a 3-gon with a vertex on the Y axis
generators:
  - [[cos(2*pi/3), -sin(2*pi/3)], [sin(2*pi/3), cos(2*pi/3)]]
  - [[-1, 0], [0, 1]]
