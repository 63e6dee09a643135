#!/usr/bin/env python3
"""Makes tests/data/planet-positions/skyfield.csv: where Venus, Mars, Jupiter and Saturn stand
and how bright they are at six instants 2000-2049, by skyfield, the independent answer
tests/astro.rs holds skydome's planets to.

    pip install skyfield==1.55 skyfield-data==7.0.0     # DE421 and the timescale, offline
    python3 tests/data/planet-positions/make.py > tests/data/planet-positions/skyfield.csv

Geocentric astrometric places (DE421, light time included) as ICRS right ascension and
declination, and skyfield's planetary_magnitude (Mallama & Hilton 2018).
"""
import warnings

import skyfield_data
from skyfield.api import Loader
from skyfield.magnitudelib import planetary_magnitude

warnings.simplefilter("ignore")
load = Loader(skyfield_data.get_skyfield_data_path())
ts = load.timescale(builtin=True)
eph = load("de421.bsp")
BODIES = [("venus", "venus"), ("mars", "mars"), ("jupiter", "jupiter barycenter"),
          ("saturn", "saturn barycenter")]
DATES = [(2000, 1, 1, 12), (2007, 8, 15, 0), (2013, 3, 3, 6), (2019, 7, 1, 12),
         (2024, 1, 11, 20), (2031, 11, 20, 18)]

print("# made by tests/data/planet-positions/make.py (skyfield 1.55, DE421); degrees, V")
print("planet,date,ra,dec,magnitude")
earth = eph["earth"]
for (y, mo, d, h) in DATES:
    t = ts.utc(y, mo, d, h)
    for name, key in BODIES:
        a = earth.at(t).observe(eph[key])
        ra, dec, _ = a.radec()
        m = float(planetary_magnitude(a))
        print(f"{name},{y:04}-{mo:02}-{d:02}T{h:02}:00:00Z,{ra._degrees:.5f},{dec.degrees:.5f},{m:.3f}")
