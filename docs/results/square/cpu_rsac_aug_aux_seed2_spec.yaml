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
      dynamics: damped
      torque_kind: pseudovector
      hidden_state: false
      hole_error_m: 0.03
      wrist_friction_nm: 0.0
      wrist_bend_nm_per_rad: 0.64
      contact: pass_through
  group: FxyR4
  agent:
    name: rsac_aug_aux
    params:
      batch_size: 8
      seq_len: 64
      lr: 0.0003
      alpha_lr: 0.001
      gamma: 0.9
      tau: 0.005
      init_alpha: 0.1
      obs_embed: 32
      action_embed: 16
      rnn: lstm
      rnn_hidden: 128
      hidden:
      - 128
      - 128
      squash: radial
      bc_weight: 0.0
      augment: true
      group_samples: 4
      critic_aux_weight: 1.0
      actor_aux_weight: 1.0
      critic_layer_norm: false
      td_clip: false
  train:
    seed: 2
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
source: specs/square_FxyR4.yaml
git_revision: 1028fd65a62664062145180b550f211e3d4481f0
git_uncommitted: false
budget_history:
- env_steps: 10000
  extended_by: f747ecf6e8f69e16c5b0784ddf1891c7c0211939
restored: this run's record was not committed; its spec is what `symrl run square_FxyR4 --profile cpu
  --seed 2 --set train.env_steps=20000` resolves to at f747ecf, the commit that extended it (docs/results/square/README.md,
  the commits table), with the params added since at the values it ran with; package versions not recorded
