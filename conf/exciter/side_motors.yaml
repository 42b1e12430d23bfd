# Two JUD 6/906 side-mounted unbalanced motors of the test screen (Table 21, Appendix A:
# 906 kg cm working moment, 45.78 kN at 960 rpm).  Table 21 puts both at g = 0.
kind: side_motors
working_moment_kgcm: 906.0
weight_setting: 1.0        # Table 21: 100 %; the campaign ran 90 % (Section 3.3)
alpha_deg: 50.0
e: 0.614                   # m above the CG
f: 0.527                   # m towards discharge
g: [0.0, 0.0]              # m, left motor, right motor (positive to the left)
offset_deg: 0.0
speed_mismatch: [0.0, 0.0] # per motor: speed factor - 1
phase_deg: [0.0, 0.0]      # per motor
