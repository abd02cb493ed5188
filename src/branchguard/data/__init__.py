"""Data: the pybullet world (human, camera, drone), the synthetic generator and loaders."""
