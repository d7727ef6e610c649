"""Small MjSpec builders, each adding one part of the world to a `mujoco.MjSpec`."""
