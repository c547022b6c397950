description: >-
  The square peg of square_FxyR4 on the truly partially observable variant
  (docs/task-variants.md): the hole lies up to 3 cm off where the robot believes it is, so no
  single observation says where it is. The paper's premise,
  that a memory-based agent solves what a memoryless one cannot (issue 29).
task:
  name: peg_in_hole
  params: {part: square, hidden_state: true}
group: FxyR4
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 100
  eval_every: 1000
eval:
  episodes: 10
