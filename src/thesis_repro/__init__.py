"""thesis-repro: a reproducible re-run of W. S. Pope (1997), *Investigation of a Bending
Vibration Absorber and, or Damper for an Internal Combustion Engine Crankshaft*.

Units throughout are the thesis's: inch (in), pound-force (lbf), second (s);
mass in lbf·s²/in, rotary inertia in lbf·in·s².
"""

__version__ = "0.1.0"
