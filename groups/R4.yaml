name: R4
description: counter-clockwise rotations by multiples of 360/4 degrees about the hole axis
generators:
  - [[cos(2*pi/4), -sin(2*pi/4)], [sin(2*pi/4), cos(2*pi/4)]]
