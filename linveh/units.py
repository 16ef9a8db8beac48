"""Unit constants shared by every linveh module.

Conventions (see the seed, NASA CR-1399, and ``shared/REFERENCE.md``):

* profiles and the roughness coefficient ``C`` are in **feet**;
* vehicle data are in **inches, pounds and seconds** (masses in lb·s²/in);
* speeds are given by users in **mph**;
* linear accelerations are reported in **g**, angular ones in **rad/s²**.
"""

#: Standard gravity, in/s².
G_IN_S2 = 386.09
#: Inches per foot.
IN_PER_FT = 12.0
#: ft/s per mph (exactly 5280/3600).
FT_S_PER_MPH = 5280.0 / 3600.0


def mph_to_ft_s(speed_mph):
    """Speed in mph -> ft/s."""
    return speed_mph * FT_S_PER_MPH


def mph_to_in_s(speed_mph):
    """Speed in mph -> in/s."""
    return speed_mph * FT_S_PER_MPH * IN_PER_FT
