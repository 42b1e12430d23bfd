# SUE 915x3355 test screen of the campaign: Appendix I, Table 21 (geometry, mass) and
# Table 22 (envelope).  Two side-mounted unbalanced motors (rpm_L, rpm_R).
# Table 21 labels J_x "pitching (x) axis": it is the roll inertia.
defaults:
  - /isolator@_global_.isolator: rubber_new    # Table 21's 330 000 N/m is the rubber buffer
  - /exciter@_global_.exciter: side_motors
  - /envelope@_global_.envelope: test_screen

name: test_screen
mass: 1720.0        # kg
Jy: 1698.5006       # kg m^2, pitch
Jx: 673.8299        # kg m^2, roll
a: 1.144            # m, CG to F2
b: 1.886            # m, CG to F1
c: 0.676            # m, CG above the isolator line
w: 1.125            # m, F1L to F1R
beta_deg: 0.0
zeta: 1.0
g: 9.81
