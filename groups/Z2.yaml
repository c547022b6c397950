name: Z2
description: the reflection of a line, x -> -x (1x1); e.g. cartpole's mirror symmetry
generators:
  - [[-1]]
