# New Resatec CH 8-160 oscillating mounts (Section 3.2.2.1, Appendix B): catalogue dynamic
# stiffness 266 N/mm vertical and 138 N/mm horizontal.  (Static stiffness ~90 N/mm at
# 60 mm: the mounts are strongly nonlinear; the virtual rig models that, this linear
# preset uses the dynamic values.)  Damping: the thesis gives none; 0.5 % of k per s as
# Table 21 does for the rubber buffer.
name: resatec_new
kind: resatec
n_per_corner: 1
kz: 266000.0
kx: 138000.0
cz: 1330.0
cx: 690.0
corners: {}
