description: >-
  The square peg of square_FxyR4 with the F/T torque declared as a polar vector, as the
  reference code transforms it. Under the reflections of FxyR4 that makes every augmented copy and
  auxiliary target wrong in the torque's sign; beside square_FxyR4 this measures what the
  reference's torque bug costs (issue 12, experiment 6).
task:
  name: peg_in_hole
  params: {part: square, torque_kind: vector, dynamics: authors}
group: FxyR4
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 100
  eval_every: 1000
eval:
  episodes: 10
