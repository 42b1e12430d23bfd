# Kwatani screen of the mathematical validation against ADAMS: Table 1 / Table 2.
# Two top-mounted unbalanced motors on orthogonal base plates.
defaults:
  - /isolator@_global_.isolator: coil_validation
  - /exciter@_global_.exciter: top_motors
  - /envelope@_global_.envelope: validation_screen

name: validation_screen
mass: 8347.0
Jy: 21444.88
Jx: 9288.72
a: 1.835
b: 2.13
c: 0.418
w: 2.916
beta_deg: 0.0
zeta: 1.0
g: 9.81
