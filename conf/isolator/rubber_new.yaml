# New Ø120 rubber buffers (Section 3.2.2.2, Table 21).  Nominal 263 N/mm, but the test
# certificate (Figure 49b) gives ~330 N/mm at the ~15 mm static compression the screen
# sits at; Table 21 uses 330 000 N/m and so do we.  Shear stiffness is not tested by the
# maker; Table 21's horizontal value reads "7x 165 000": the "7x" is a copy slip from
# Table 3 (the large screen has 7 springs per corner, the test screen one buffer), so
# kx = 165 000 N/m (half of kz) for one buffer.  Damping as Table 21: 0.5 % of k per s.
name: rubber_new
kind: rubber
n_per_corner: 1     # isolators per corner: multiplies kz and kx (not the damping, given per corner)
kz: 330000.0        # N/m per isolator
kx: 165000.0        # N/m per isolator
cz: 1650.0          # N s/m per corner
cx: 825.0           # N s/m per corner
corners: {}         # per-corner overrides, e.g. {F2R: {kz: 115000.0, kx: 80000.0, kind: coil}}
