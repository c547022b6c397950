name: FxR5
description: R5 with the reflection y -> -y (the reference code's FlipXRotXY5); symmetric for a 5-gon with a vertex on the X axis
generators:
  - [[cos(2*pi/5), -sin(2*pi/5)], [sin(2*pi/5), cos(2*pi/5)]]
  - [[1, 0], [0, -1]]
