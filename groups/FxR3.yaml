name: FxR3
description: R3 with the reflection y -> -y (the reference code's FlipXRotXY3); symmetric for a 3-gon with a vertex on the X axis
generators:
  - [[cos(2*pi/3), -sin(2*pi/3)], [sin(2*pi/3), cos(2*pi/3)]]
  - [[1, 0], [0, -1]]
