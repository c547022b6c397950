name: R5
description: counter-clockwise rotations by multiples of 360/5 degrees about the hole axis
generators:
  - [[cos(2*pi/5), -sin(2*pi/5)], [sin(2*pi/5), cos(2*pi/5)]]
