"""clarinet_core: the physics behind the executable edition of
*Analytical determination of the attack transient in a clarinet with
time-varying blowing pressure* (Almeida, Bergeot, Vergez, Gazengel).
"""
from .model import F, G, G_inverse, dG
from .fixed_point import (GAMMA_ST, gamma_st, gamma_ss, fixed_point, dG_fixed,
                          d2G_fixed, two_state_amplitude, two_state_x,
                          static_bifurcation)
