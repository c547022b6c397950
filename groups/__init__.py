"""Shipped group definitions (one YAML file per group), installed as `symrl.group_files`."""
