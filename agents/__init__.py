"""Agent plugins: one module per agent family; importing this package registers them."""
