name: R2
description: counter-clockwise rotations by multiples of 360/2 degrees about the hole axis
generators:
  - [[cos(2*pi/2), -sin(2*pi/2)], [sin(2*pi/2), cos(2*pi/2)]]
