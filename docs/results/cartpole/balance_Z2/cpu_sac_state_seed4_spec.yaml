spec:
  task:
    name: cartpole
    params:
      swing_up: false
      max_episode_steps: 250
      action_repeat: 4
  group: Z2
  agent:
    name: sac_state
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
  train:
    seed: 4
    env_steps: 20000
    demos: 0
    demo_dir: null
    warmup_steps: 1000
    updates_per_step: 1.0
    eval_every: 1000
    checkpoint_every: 1000
    buffer_episodes: 2000
    explore_deterministic: false
  eval:
    episodes: 10
    seed_offset: 10000
  profile: cpu
source: specs/cartpole_balance_Z2.yaml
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
git_revision: 0525fb1415579ca8907b3bbf384f924b8f3286c3
git_uncommitted: false
