description: >-
  A cross-shaped peg (arms 16 mm wide, 48 mm tip to tip), 1 mm clearance; its outline has the
  square's symmetry, D4 = FxyR4 (rotations by 90° and both axis reflections). The worked example
  of docs/new-part-shape.md.
task:
  name: peg_in_hole
  params:
    part: custom
    shape:
      kind: outline
      vertices: [[0.008, 0.024], [-0.008, 0.024], [-0.008, 0.008], [-0.024, 0.008],
                 [-0.024, -0.008], [-0.008, -0.008], [-0.008, -0.024], [0.008, -0.024],
                 [0.008, -0.008], [0.024, -0.008], [0.024, 0.008], [0.008, 0.008]]
group: FxyR4
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 100
  eval_every: 1000
eval:
  episodes: 10
