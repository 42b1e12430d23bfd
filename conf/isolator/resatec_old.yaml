# Old/used (~4 year) Resatec CH 8-160: Section 4 estimates them ~10 % stiffer than new at
# the operating compression (Figure 48: softer below 35 mm, stiffer above).
name: resatec_old
kind: resatec
n_per_corner: 1
kz: 292600.0
kx: 151800.0
cz: 1463.0
cx: 759.0
corners: {}
