description: >-
  Group-size ablation (issue 12, experiment 5): the square peg of square_FxyR4 with only the quarter turns (order 4),
  a subgroup of its best group FxyR4. The paper: a bigger group learns faster.
task:
  name: peg_in_hole
  params: {part: square, dynamics: authors}
group: R4
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 100
  eval_every: 1000
eval:
  episodes: 10
