description: >-
  Group-size ablation (issue 12, experiment 5): the hexagon peg of hexagon_R6 with only the rotations by 120° (order 3),
  a subgroup of its best group R6. The paper: a bigger group learns faster.
task:
  name: peg_in_hole
  params: {part: hexagon, dynamics: authors}
group: R3
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 200
  eval_every: 1000
eval:
  episodes: 10
