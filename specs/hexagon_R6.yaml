description: >-
  Peg-in-hole with a soft wrist, hexagon (20 mm inradius) peg, 1 mm clearance, 40 mm deep hole; RSAC-Aug-Aux
  with the paper's best group for this shape (R6) and the paper's 200 demonstrations.
task:
  name: peg_in_hole
  params: {part: hexagon, dynamics: authors}
group: R6
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 200
  eval_every: 1000
eval:
  episodes: 10
