description: >-
  dm_control cart-pole swing-up observing positions only (cart x, cos θ, sin θ; no velocities),
  so the policy needs memory; RSAC-Aug-Aux with the mirror symmetry x → −x, θ → −θ, a → −a (Z2).
  No expert: training starts from random-action warm-up episodes (they count toward env_steps).
task:
  name: cartpole
  params: {swing_up: true, max_episode_steps: 250, action_repeat: 4}
group: Z2
agent:
  name: rsac_aug_aux
train:
  env_steps: 100000
  demos: 0
  warmup_steps: 1000
  eval_every: 1000
eval:
  episodes: 10
