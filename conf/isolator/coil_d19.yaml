# Ø19x123x250 coil spring (Section 3.2.2.3): calculated 115 N/mm vertical, 80 N/mm horizontal.
name: coil_d19
kind: coil
n_per_corner: 1
kz: 115000.0
kx: 80000.0
cz: 575.0
cx: 400.0
corners: {}
