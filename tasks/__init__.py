"""Task plugins: one folder per task; importing this package registers them."""
