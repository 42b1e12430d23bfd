# `screenwatch calibrate`: fit the test screen's twin per isolator configuration to the
# static compressions of Table 6 and the rigid-body-mode (RBM) frequencies of Table 8
# (thesis Sections 3.8.1, 4.1-4.2), then check the fitted per-type parameters against the
# configurations that change isolators (1, 3, 4, 6/7, 8).  Parameter names and the
# pairing rule: pipeline/dynamics/calibration.py.  The base screen is the composed
# `screen` (test_screen: Appendix I, Table 21); the isolator preset per type is below.
write: true                     # write the calibrated presets and the twin table
outputs:
  screen_dir: conf/screen/calibrated        # screen=calibrated/<fit>_<cond>
  isolator_dir: conf/isolator/calibrated    # isolator=calibrated/<fit>_<cond> (the screen's default)
  twin_table: conf/campaign/calibrated_twin.yaml
  report_dir: reports/calibration

# Residual units: compressions in mm over the tape measure's +-2 mm (Section 3.8.1);
# frequencies relative over freq_sigma (EMA repeatability, Table 8's hot-cold spread of
# the coil springs is < 2 %); goal: every fitted RBM within freq_tol, compressions within 2 mm.
static_tol_mm: 2.0
freq_sigma_rel: 0.01
freq_tol_rel: 0.05
damping_sigma_rel: 0.2

# Bounds per parameter (factors on the preset unless stated; cg_* in m).  Inertias
# +-30 % about Table 21: the CAD values are taken as good to that.
bounds:
  kz_static: [0.2, 5.0]
  kz_static.L: [0.8, 1.25]      # left/right asymmetry of the static stiffness
  dyn_ratio: [1.0, 12.0]        # dynamic/static: >= 1 for an elastomer
  kx: [0.3, 3.0]
  cg_along: [-0.3, 0.3]
  cg_up: [-0.2, 0.2]
  Jy: [0.7, 1.3]
  Jx: [0.7, 1.3]
  zeta: [0.05, 20.0]

# Per isolator type: the preset it starts from, its dynamic/static ratio at the start and
# the parameters fitted (`free`).  kx is not fitted: Table 8's Z-response RBMs do not
# contain the surge mode, and pitch alone cannot separate kx from Jy (the `probe` below
# shows it); kx keeps the preset's kx/kz ratio.  cg_up is not fitted either (probe).
# Resatec: catalogue 266 N/mm dynamic over ~90 N/mm static at 60 mm (Section 3.2.2.1).
# Rubber: the preset's 330 N/mm is the certificate's secant at ~15 mm (static), ratio 1 to start.
# Coil: linear, but the closed-ground ends seat over the first ~8 mm (Figure 50), so the
# secant at ~30 mm is a few % under the tangent: ratio 1 to 1.15.
types:
  resatec:
    preset: resatec_new
    dyn_ratio0: 2.956
    free: [kz_static, kz_static.L, cg_along, dyn_ratio, Jx, Jy]
  coil:
    preset: coil_d20
    dyn_ratio0: 1.0
    free: [kz_static, kz_static.L, cg_along, dyn_ratio, Jx, Jy]
    bounds:
      dyn_ratio: [1.0, 1.15]
  rubber:
    preset: rubber_new
    dyn_ratio0: 1.0
    free: [kz_static, kz_static.L, cg_along, dyn_ratio, Jx, Jy]

# The rig's 6-DOF twin (pipeline/dynamics/rigid6.py), fitted after each 4-DOF fit and
# starting from it: by default the same free parameters plus the lateral stiffness factor
# `ky` and the yaw inertia factor `Jz` (a type's `free` replaces that list; what is not
# free stays at the 4-DOF solution), against every RBM of Table 8 paired by `twin_dof`
# (default: `dof`); `starts` lists extra starting points (the lowest cost is kept).
# ky starts at ky_over_kx * kx.  The twin's static shear is its dynamic kx (the rig's
# shear laws are linear).  Jz bounds: Table 21 gives none; a rigid body's inertias obey
# |Jy - Jx| <= Jz <= Jy + Jx, i.e. 1024-2372 kg m^2 with Table 21's Jy/Jx: factors on 1960.
twin:
  Jz: 1960.0
  bounds:
    ky: [0.05, 50.0]
    Jz: [0.52, 1.21]
  types:
    # Resatec: very stiff laterally (Section 4.2); start at the rig's old 6 MN/m per corner.
    resatec: {ky_over_kx: 21.5}
    # Coil springs and rubber buffers are axisymmetric: lateral = horizontal shear at the start.
    coil: {ky_over_kx: 1.0}
    rubber: {ky_over_kx: 1.0}

# Identifiability probe: every fit is repeated from its solution with these parameters
# also free, and the report lists what the data can and cannot pin.
probe: [kx, cg_up]

# Fitted configurations (Table 5): compressions in mm (Table 6), RBMs in Hz (Table 8, ICP
# Z responses).  dof: the model DOF the measured mode is paired with by its shape
# (Section 4.2: bounce, then roll, then pitch; Resatec RBM 3 is lateral/yaw: dof null).
# fit: auto = fitted unless out of the 4-DOF model's reach (roll above the
# roll/bounce ratio the Jx bound allows; see roll_bounce_ratio_limit).
fits:
  config2:
    config: 2
    type: resatec
    cold:
      static_mm: {F1R: 43, F1L: 45, F2R: 64, F2L: 58}
      modes:
        - {label: RBM 1, freq_hz: 5.59, dof: z}
        - {label: RBM 2, freq_hz: 9.17, dof: roll, fit: auto, twin_dof: pitch, note: "rolling with some pitching (Section 4.2)",
           twin_note: "paired with the pitch mode: with the lateral stiffness RBM 3 needs, roll sways with y at ~3.3 Hz (a mode Table 8 does not list); read as roll, RBM 2 needs kx x25 (surge at 26 Hz, above the running speed) and misses Table 6 by up to 4.7 mm"}
        - {label: RBM 3, freq_hz: 19.37, dof: null, twin_dof: lateral, twin_note: "yaw with lateral sway: the Resatec's lateral stiffness", note: "lateral/yaw (Section 4.2, Figure 105): no lateral DOF in the 4-DOF model"}
    hot:
      static_mm: {F1R: 44, F1L: 45, F2R: 63, F2L: 56}
      modes:
        - {label: RBM 1, freq_hz: 5.30, dof: z}
        - {label: RBM 2, freq_hz: 8.97, dof: roll, fit: auto, twin_dof: pitch, note: "rolling with some pitching (Section 4.2)",
           twin_note: "paired with the pitch mode: with the lateral stiffness RBM 3 needs, roll sways with y at ~3.3 Hz (a mode Table 8 does not list); read as roll, RBM 2 needs kx x25 (surge at 26 Hz, above the running speed) and misses Table 6 by up to 4.7 mm"}
        - {label: RBM 3, freq_hz: 19.46, dof: null, twin_dof: lateral, twin_note: "yaw with lateral sway: the Resatec's lateral stiffness", note: "lateral/yaw (Section 4.2, Figure 105): no lateral DOF in the 4-DOF model"}
  config5:
    config: 5
    type: coil
    cold:
      static_mm: {F1R: 25, F1L: 29, F2R: 40, F2L: 36}
      modes:
        - {label: RBM 1, freq_hz: 2.82, dof: z}
        - {label: RBM 2, freq_hz: 4.47, dof: roll, fit: auto}
        - {label: RBM 3, freq_hz: 5.16, dof: pitch}
    hot:
      static_mm: {F1R: 27, F1L: 30, F2R: 41, F2L: 37}
      modes:
        - {label: RBM 1, freq_hz: 2.82, dof: z}
        - {label: RBM 2, freq_hz: 4.40, dof: roll, fit: auto}
        - {label: RBM 3, freq_hz: 5.16, dof: pitch}
  config9:
    config: 9
    type: rubber
    cold:
      static_mm: {F1R: 11, F1L: 14, F2R: 17, F2L: 13}
      modes:
        - {label: RBM 1, freq_hz: 5.06, dof: z}
        - {label: RBM 2, freq_hz: 5.63, dof: roll, fit: auto}
        - {label: RBM 3, freq_hz: 8.34, dof: pitch}
    hot:
      static_mm: {F1R: 10, F1L: 14, F2R: 17, F2L: 12}
      modes:
        - {label: RBM 1, freq_hz: 4.75, dof: z}
        - {label: RBM 2, freq_hz: 5.17, dof: roll, fit: auto}
        - {label: RBM 3, freq_hz: 7.82, dof: pitch}

# Checks: the fitted per-type twin with per-corner isolator changes, predicted (not
# fitted) and compared with Table 6 and, where Table 8 gives them, with the measured RBM
# changes relative to the fitted baseline ("Difference all isolators / F2R isolator fault").
# Old Resatec ~+10 % stiffer (Section 4); Ø19 spring = 115/140 (kz) and 80/90 (kx) of Ø20.
checks:
  config1:
    config: 1
    from: config2
    changes: {all: {kz: 1.10, kx: 1.10}}
    cold:
      static_mm: {F1R: 43, F1L: 55, F2R: 66, F2L: 65}
      freq_change_pct: {RBM 1: 11.4, RBM 2: 16.7, RBM 3: 3.3}
    hot:
      static_mm: {F1R: 45, F1L: 52, F2R: 63, F2L: 62}
      freq_change_pct: {RBM 1: 1.1, RBM 2: 4.0, RBM 3: -0.1}
  config3:
    config: 3
    from: config2
    changes: {F2R: {kz: 1.10, kx: 1.10}}
    note: "Table 6 footnote: the F2R Resatec's uncompressed length was 351 mm, not the 368 mm the 75/77 mm are taken from"
    cold:
      static_mm: {F1R: 48, F1L: 44, F2R: 75, F2L: 59}
      alt_static_mm: {F2R: 58}      # 75 - (368 - 351)
      freq_change_pct: {RBM 1: -1.7, RBM 2: 0.7, RBM 3: 1.2}
    hot:
      static_mm: {F1R: 49, F1L: 43, F2R: 77, F2L: 63}
      alt_static_mm: {F2R: 60}
      freq_change_pct: {RBM 1: -1.3, RBM 2: -1.3, RBM 3: -1.3}
  config4:
    config: 4
    from: config5
    changes: {all: {kz: 0.82143, kx: 0.88889, kind: coil}}
    cold:
      static_mm: {F1R: 28, F1L: 33, F2R: 47, F2L: 44}
      freq_change_pct: {RBM 1: -12.4, RBM 2: -10.3, RBM 3: -16.4}
    hot:
      static_mm: {F1R: 27, F1L: 35, F2R: 47, F2L: 45}
      freq_change_pct: {RBM 1: -12.1, RBM 2: -8.1, RBM 3: -16.1}
  config6:
    config: 6
    from: config5
    changes: {F2R: {kz: 0.82143, kx: 0.88889, kind: coil}}
    note: "test cancelled (ICP saturation); compressions only"
    cold:
      static_mm: {F1R: 30, F1L: 27, F2R: 45, F2L: 39}
    hot:
      static_mm: {F1R: 30, F1L: 27, F2R: 47, F2L: 40}
  config7:
    config: 7
    from: config5
    changes: {F2R: {kz: 0.82143, kx: 0.88889, kind: coil}}
    cold:
      static_mm: {F1R: 30, F1L: 28, F2R: 46, F2L: 40}
      freq_change_pct: {RBM 1: -5.0, RBM 2: -4.0, RBM 3: -1.8}
    hot:
      static_mm: {F1R: 30, F1L: 27, F2R: 47, F2L: 40}
      freq_change_pct: {RBM 1: -4.9, RBM 2: -3.2, RBM 3: -1.9}
  config8:
    config: 8
    from: config9
    changes: {}
    note: "same rubber buffers as config 9, ICP sensors on wooden blocks"
    cold:
      static_mm: {F1R: 10, F1L: 14, F2R: 16, F2L: 12}
    hot:
      static_mm: {F1R: 10, F1L: 13, F2R: 15, F2L: 10}
