spec:
  task:
    name: peg_in_hole
    params:
      part: square
      shape: null
      clearance_m: 0.001
      hole_depth_m: 0.04
      peg_length_m: 0.1
      plate_radius_m: 0.09
      max_episode_steps: 200
      force_penalty: 0.1
      force_threshold_n: 25.0
      insertion_depth_m: 0.03
      n_substeps: 50
      expert_style: human
      demonstrator: expert
      torque_kind: pseudovector
      dynamics: authors
      hidden_state: true
      hole_error_m: 0.03
      wrist_friction_nm: 0.0
      wrist_bend_nm_per_rad: 0.64
      contact: solid
  group: FxyR4
  agent:
    name: rsac_aug_aux
    params:
      lr: 0.0003
      alpha_lr: 0.001
      gamma: 0.9
      tau: 0.005
      init_alpha: 0.1
      hidden:
      - 128
      - 128
      squash: radial
      bc_weight: 0.0
      critic_layer_norm: true
      td_clip: false
      batch_size: 8
      seq_len: 64
      obs_embed: 32
      action_embed: 16
      rnn: lstm
      rnn_hidden: 128
      augment: true
      group_samples: 2
      critic_aux_weight: 1.0
      actor_aux_weight: 1.0
  train:
    seed: 0
    env_steps: 20000
    demos: 100
    demo_dir: null
    warmup_steps: 0
    updates_per_step: 1.0
    eval_every: 1000
    checkpoint_every: 1000
    buffer_episodes: 2000
    explore_deterministic: false
  eval:
    episodes: 10
    seed_offset: 10000
  profile: cpu
source: specs/square_FxyR4_hidden.yaml
versions:
  symrl: 0.1.0
  jax: 0.10.2
  jaxlib: 0.10.2
  dm-haiku: 0.0.17
  optax: 0.2.9
  distrax: 0.1.9
  dm-control: 1.0.52
  mujoco: 4.0.1
  sympy: 1.14.0
  numpy: 2.4.6
git_revision: 8681463454f853f0a53fa210246c8178b42ab179
git_uncommitted: true
