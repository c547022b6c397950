description: >-
  A five-pointed star peg (points 24 mm from the centre, notches 10 mm), 1 mm clearance, written as
  one piece of its outline that the group FxR5 expands exactly (docs/new-part-shape.md). Its
  symmetry is FxR5 (rotations by 72° and the mirror y → -y); FyR5 is not a symmetry of it.
task:
  name: peg_in_hole
  params:
    part: custom
    shape:
      kind: symmetric
      group: FxR5
      vertices: [[0.024, 0], ["0.010*cos(pi/5)", "0.010*sin(pi/5)"]]
group: FxR5
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 100
  eval_every: 1000
eval:
  episodes: 10
