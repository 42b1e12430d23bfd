# Two top-mounted unbalanced motors of the validation screen (Table 1).
kind: top_motors
working_moment_kgcm: 4462.0
weight_setting: 1.0
alpha_deg: 50.0
e: [1.155, 0.384]          # m, top motor, bottom motor
f: [0.239, 1.158]
offset_deg: 0.0
speed_mismatch: [0.0, 0.0]
phase_deg: [0.0, 0.0]
