# How a single run is integrated and sampled.
fs: 1200.0          # output rate, Hz (thesis: HBM QuantumX at 1200 Hz)
engine: exact       # exact (linear model, exact discretisation) | rk4 (fixed step, Table 22 h)
nonlinear: false    # large-angle kinematics (Eq. 10-21); needs engine=rk4
outputs: [acc, disp, vel]
dofs: 4             # 4: the thesis's (x, z, pitch, roll) model; 6: adds lateral bounce and yaw (exact engine only)
