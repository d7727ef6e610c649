"""MuJoCo simulation: scenes built with MjSpec, rendered RGB-D frames with ground truth.

Never imports `hri`.
"""
