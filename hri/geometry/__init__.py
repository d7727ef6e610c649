"""Pure geometry over numpy arrays: Euler angles (paper Eq. 6-8), pinhole camera, rigid transforms.

Frames follow the project conventions: OpenCV camera frame (x right, y down, z forward), 3x3 K,
4x4 homogeneous poses T_a_b mapping points from frame b to frame a, radians inside.
"""
