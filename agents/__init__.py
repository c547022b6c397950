"""Agent plugins; importing a module registers its names (the registry imports them all).

  sac.py        sac_state, sac_obs            Markov MLP SAC
  rsac.py       rsac, rsac_aug, rsac_aux,     one recurrent SAC agent; the variants differ only
                rsac_aug_aux                  in `augment` and the two aux-loss weights
  rsac_equi.py  rsac_equi                     the RSAC networks built from equivariant layers

Shared pieces, once each: learner.py (the update), networks.py (layers, recurrent cores,
heads), sac_losses.py (SAC and symmetric losses, augmentation), squash.py (tanh / radial),
and symrl/equivariant.py (the basis solver).
"""
