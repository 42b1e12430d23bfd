# Ø20x124x260 coil spring (Section 3.2.2.3): calculated 140 N/mm vertical, 90 N/mm
# horizontal, confirmed by the quasi-static test (Figure 50).  Steel: low damping, 0.5 %
# of k per s as the thesis's other presets.
name: coil_d20
kind: coil
n_per_corner: 1
kz: 140000.0
kx: 90000.0
cz: 700.0
cx: 450.0
corners: {}
