# Three exciter gearboxes on one shaft line of the large screen (Table 3, Eq. 28-29).
kind: gearbox
working_moment_kgcm: 12371.0   # per gearbox
weight_setting: 1.0
alpha_deg: 45.0
e: 1.135
f: 1.192
g: [1.279, 0.0, -1.279]
gearbox_phase_deg: [0.0, 0.0, 0.0]   # delta_i: coupling phase error per gearbox
offset_deg: 0.0
speed_mismatch: [0.0]
phase_deg: [0.0]
