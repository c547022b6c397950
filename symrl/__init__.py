"""symrl: symmetry-aware reinforcement learning for symmetric POMDPs."""

__version__ = "0.1.0"
