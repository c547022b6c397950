description: >-
  Peg-in-hole with a soft wrist, round (40 mm, a 24-gon) peg, 1 mm clearance, 40 mm deep hole; RSAC-Aug-Aux
  with the paper's best group for this shape (FxyR4) and the paper's 100 demonstrations.
task:
  name: peg_in_hole
  params: {part: round, dynamics: authors}
group: FxyR4
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 100
  eval_every: 1000
eval:
  episodes: 10
