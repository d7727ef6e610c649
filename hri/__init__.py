"""The HRI framework: perception, verbal commands, users of interest, pointing, gaze and fusion.

Runs on any RGB-D camera; never imports `sim`, `scenes` or `evaluation`.
Conventions (see README): OpenCV camera frame (x right, y down, z forward), intrinsics as a
3x3 K, images RGB uint8, depth float32 metres with NaN for no reading, angles in degrees at the
user surface and radians inside, poses as 4x4 homogeneous transforms.
"""
