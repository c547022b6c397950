"""symrl: the core package `symrl` plus the plugin folders, installed under the `symrl.` namespace.

The repository keeps `groups/`, `tasks/` and `agents/` at the top so a newcomer finds them, but
they install as `symrl.group_files`, `symrl.tasks` and `symrl.agents`: nothing named `tasks` or
`agents` lands in site-packages, and no sys.path tricks are needed (see README, "Layout").
"""

from setuptools import find_packages, setup

PLUGIN_DIRS = {"symrl.group_files": "groups", "symrl.tasks": "tasks", "symrl.agents": "agents",
               "symrl.spec_files": "specs"}


def plugin_packages() -> tuple[list[str], dict[str, str]]:
    packages, package_dir = [], {}
    for prefix, folder in PLUGIN_DIRS.items():
        package_dir[prefix] = folder
        packages.append(prefix)
        for sub in find_packages(folder):
            packages.append(f"{prefix}.{sub}")
            package_dir[f"{prefix}.{sub}"] = f"{folder}/{sub.replace('.', '/')}"
    return packages, package_dir


packages, package_dir = plugin_packages()

setup(
    name="symrl",
    version="0.1.0",
    description="Symmetry-aware reinforcement learning for symmetric POMDPs",
    python_requires=">=3.11",
    packages=find_packages(include=["symrl", "symrl.*"]) + packages,
    package_dir={"symrl": "symrl", **package_dir},
    package_data={"symrl.group_files": ["*.yaml"], "symrl.spec_files": ["*.yaml"]},
    install_requires=[
        "jax[cpu]>=0.10,<0.12",
        "dm-haiku>=0.0.17",
        "optax>=0.2.8",
        "distrax>=0.1.9",
        "dm-control>=1.0.50",
        "dm-env>=1.6",
        "mujoco>=4.0.1,<4.1",
        "sympy>=1.14",
        "pyyaml>=6.0",
        "numpy>=2.0",
        "tensorboardX>=2.6",
        "tqdm>=4.66",
        "matplotlib>=3.8",
        "imageio>=2.34",
    ],
    extras_require={
        "test": ["pytest>=8", "pytest-xdist>=3.5", "ray>=2.40", "gymnasium>=1.0"],
        "ray": ["ray>=2.40"],
        "video": ["imageio-ffmpeg>=0.5"],
        "gym": ["gymnasium>=1.0"],
        "ur": ["ur-rtde>=1.5"],   # the UR robot backend (docs/real-robot.md); never run on a robot
    },
    entry_points={"console_scripts": ["symrl=symrl.cli:main"]},
)
