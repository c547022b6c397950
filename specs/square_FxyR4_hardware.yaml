description: >-
  The paper's real-robot experiment (section VI): the square peg, RSAC-Aug-Aux with FxyR4, 100
  demonstrations, 50-step episodes with steps of up to 1 cm in x, y and 0.25 cm in z, the F/T
  sensor before the soft wrist (50 Hz low-pass, tared at each reset), -0.1 above 10 N, -5 for
  leaving the allowed distance, 10k steps with 5 evaluation episodes every 500. backend mujoco
  runs it on the simulated model; a lab with a UR arm sets backend ur and a calibration file
  (docs/real-robot.md).
task:
  name: peg_in_hole_hardware
  params: {part: square, backend: mujoco, dynamics: authors}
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
