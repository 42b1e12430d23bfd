# Coil springs of the large screen, Table 3: "7x 230 500" N/m vertical and "7x 92 000"
# horizontal per corner = 7 springs per corner, so the corner stiffness is 7 times the
# spring's (this gives the ~2 Hz vertical and ~1.3 Hz horizontal decay the thesis measured,
# Section 2.4.2).  Damping is given per corner (2305 / 920 N s/m, 1 % of one spring's k)
# without a "7x", and taken literally; the screen's zeta = 3 scales it.
name: coil_large_7x
kind: coil
n_per_corner: 7
kz: 230500.0
kx: 92000.0
cz: 2305.0
cx: 920.0
corners: {}
