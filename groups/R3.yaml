name: R3
description: counter-clockwise rotations by multiples of 360/3 degrees about the hole axis
generators:
  - [[cos(2*pi/3), -sin(2*pi/3)], [sin(2*pi/3), cos(2*pi/3)]]
