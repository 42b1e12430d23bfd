# Kwatani screen of the experimental validation: Table 3 / Table 4.  Three exciter
# gearboxes, 7 coil springs per corner, 21 degree deck.  Damping scaled by zeta = 3 as the
# thesis did to match the measured decay.
defaults:
  - /isolator@_global_.isolator: coil_large_7x
  - /exciter@_global_.exciter: gearbox
  - /envelope@_global_.envelope: large_screen

name: large_screen
mass: 34250.0
Jy: 303935.64
Jx: 94084.46
a: 3.845
b: 3.847
c: 0.432
w: 4.35
beta_deg: 21.0
zeta: 3.0
g: 9.81
