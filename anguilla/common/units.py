"""Units: the library works in SI; the paper (and the notebooks) use cm, s, g and MPa.

This is the one module that knows the conversion factors. Multiply a value in the paper's
unit by the constant to get SI; divide an SI value by it to get the paper's unit, e.g.
``20 * units.CM`` is 0.2 m and ``speed / units.CM_PER_S`` is a speed in cm/s.

The paper's own code worked in g, cm and ms (docs/readings.md#units); only the presentation units cm, s,
MPa and g/cm^3 appear in the notebooks.
"""
CM = 1.0e-2  #: metre per centimetre
CM_PER_S = 1.0e-2  #: (m/s) per (cm/s)
MPA = 1.0e6  #: pascal per megapascal
G_PER_CM3 = 1.0e3  #: (kg/m^3) per (g/cm^3)
MS = 1.0e-3  #: second per millisecond
#: metres per unit of the lengths of digitised midline tables (anguilla.common.midline_table)
LENGTH_UNITS = {"mm": 1.0e-3, "cm": CM, "m": 1.0}

#: Water at room temperature, as in Sect. 4.3 of the paper.
WATER_VISCOSITY = 1.0e-3  # Pa s
WATER_DENSITY = 1.0e3  # kg/m^3


def to_cm(metres):
    """Length in m -> cm."""
    return metres / CM


def from_cm(centimetres):
    """Length in cm -> m."""
    return centimetres * CM


def to_mpa(pascals):
    """Stress or modulus in Pa -> MPa."""
    return pascals / MPA


def from_mpa(megapascals):
    """Stress or modulus in MPa -> Pa."""
    return megapascals * MPA
