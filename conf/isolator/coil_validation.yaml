# Coil springs of the validation screen, Table 1: per corner, damping 0.5 % of k per s.
name: coil_validation
kind: coil
n_per_corner: 1
kz: 590000.0
kx: 300000.0
cz: 2950.0
cx: 1500.0
corners: {}
