#!/usr/bin/env python3
"""Makes tests/data/star-positions/astropy.csv: where 20 named stars of src/stars/hipparcos.csv
stand in three skies, by astropy, the independent answer tests/astro.rs holds skydome to.

    pip install astropy==8.0.3      # with astropy-iers-data, offline
    python3 tests/data/star-positions/make.py > tests/data/star-positions/astropy.csv

astropy's AltAz frame: apparent places (precession-nutation IAU 2006/2000A, annual aberration,
light deflection, polar motion and UT1 from the bundled IERS tables), refracted for 1010 hPa,
10 °C, dry air at 550 nm (the standard atmosphere of skydome's refraction), and unrefracted
(pressure 0).
"""
import csv
import warnings

from astropy import units as u
from astropy.coordinates import AltAz, EarthLocation, SkyCoord
from astropy.time import Time
from astropy.utils import iers

iers.conf.auto_download = False
warnings.simplefilter("ignore")

STARS = {
    32349: "Sirius", 30438: "Canopus", 69673: "Arcturus", 91262: "Vega", 24608: "Capella",
    24436: "Rigel", 37279: "Procyon", 27989: "Betelgeuse", 97649: "Altair", 21421: "Aldebaran",
    80763: "Antares", 65474: "Spica", 37826: "Pollux", 113368: "Fomalhaut", 102098: "Deneb",
    49669: "Regulus", 11767: "Polaris", 54061: "Dubhe", 67301: "Alkaid", 7588: "Achernar",
}
# Date (UTC), latitude, longitude: a northern spring night, a southern winter one, an arctic
# December day 25 years from the catalogue's epoch.
SKIES = [
    ("2024-04-23T23:00:00Z", 45.0, 10.0),
    ("2019-07-01T12:30:00Z", -33.9, 18.4),
    ("2025-12-21T03:00:00Z", 69.6, -140.0),
]

catalogue = {}
with open("src/stars/hipparcos.csv") as f:
    for row in csv.reader(line for line in f if not line.startswith("#")):
        catalogue[int(row[0])] = (float(row[1]), float(row[2]))

print("# made by tests/data/star-positions/make.py (astropy 8.0.3); degrees")
print("hip,name,date,latitude,longitude,altitude_refracted,altitude,azimuth")
for date, lat, lon in SKIES:
    t = Time(date.rstrip("Z"), scale="utc")
    site = EarthLocation(lat=lat * u.deg, lon=lon * u.deg, height=0 * u.m)
    for hip, name in STARS.items():
        ra, dec = catalogue[hip]
        star = SkyCoord(ra=ra * u.deg, dec=dec * u.deg, frame="icrs")
        refracted = star.transform_to(AltAz(obstime=t, location=site, pressure=1010 * u.hPa,
                                            temperature=10 * u.deg_C, relative_humidity=0,
                                            obswl=0.55 * u.micron))
        true = star.transform_to(AltAz(obstime=t, location=site, pressure=0 * u.hPa))
        print(f"{hip},{name},{date},{lat},{lon},{refracted.alt.deg:.5f},{true.alt.deg:.5f},"
              f"{true.az.deg:.5f}")
