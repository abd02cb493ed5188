"""Training and evaluation of the float models (PyTorch)."""
