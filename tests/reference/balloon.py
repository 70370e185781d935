"""The analytic limit of the constitutive law: a uniformly stretched spherical balloon."""


def sphere_pressure(stretch):
    """Pressure p = P R/(mu H) of a uniformly stretched spherical neo-Hookean balloon.

    Reference radius R, thickness H: p = 2 (l^-1 - l^-7); maximum at l = 7^(1/6).
    """
    return 2.0 * (stretch**-1 - stretch**-7)
