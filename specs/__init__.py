"""Shipped experiment specs, installed as `symrl.spec_files` so `symrl run NAME` works anywhere."""
