description: >-
  The paper's hardware transfer (section VI): the protocol of square_FxyR4_hardware with a round
  peg and a 50 µm clearance, 20 times smaller (the paper: 9 of 20 on the robot). It differs from square_FxyR4_hardware only in the part and the clearance; evaluate
  the square's policies on it with symrl eval RUN --spec round_FxyR4_hardware_50um.
task:
  name: peg_in_hole_hardware
  params: {part: round, clearance_m: 0.00005, backend: mujoco, dynamics: authors}
group: FxyR4
agent:
  name: rsac_aug_aux
train:
  env_steps: 10000
  demos: 100
  eval_every: 500
  checkpoint_every: 250
eval:
  episodes: 5
