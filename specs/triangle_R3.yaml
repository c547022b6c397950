description: >-
  Peg-in-hole with a soft wrist, triangle (12 mm inradius) peg, 1 mm clearance, 40 mm deep hole; RSAC-Aug-Aux
  with the paper's best group for this shape (R3) and the paper's 100 demonstrations.
task:
  name: peg_in_hole
  params: {part: triangle, dynamics: authors}
group: R3
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 100
  eval_every: 1000
eval:
  episodes: 10
