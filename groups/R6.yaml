name: R6
description: counter-clockwise rotations by multiples of 360/6 degrees about the hole axis
generators:
  - [[cos(2*pi/6), -sin(2*pi/6)], [sin(2*pi/6), cos(2*pi/6)]]
