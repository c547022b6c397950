name: FyR5
description: R5 with the reflection x -> -x (the paper's name); symmetric for a 5-gon with a vertex on the Y axis
generators:
  - [[cos(2*pi/5), -sin(2*pi/5)], [sin(2*pi/5), cos(2*pi/5)]]
  - [[-1, 0], [0, 1]]
