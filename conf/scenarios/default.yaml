# Simulated datasets (issue 3).  Every nuisance is drawn per run, recorded as a column and
# can be switched off with its `enabled: false`.  Fractions are relative changes.
seed: 1234
n_runs: 24000                # training runs (scenarios x repeats).  The trees stayed data-bound: on the nuisance split,
                             # 930, 1 860, 3 720 and 7 380 fit rows scored 0.63, 0.71, 0.80 and 0.855 macro-F1
repeats: 3                   # runs per scenario: same fault and nuisances, new noise and operating jitter
# The test screen calibrated to its healthy configurations 2 (Resatec), 5 (coil) and 9 (rubber),
# cold (`screenwatch calibrate`: stiffness, CG and inertias fitted to Tables 6 and 8).  The 6-DOF
# fit (calibrated6/) adds the lateral shear and yaw inertia that Table 8's measured modes need (the
# rubber's yaw at 2.4 Hz, the Resatec's lateral/yaw RBM 3 at 19.4 Hz); the virtual rig uses the same
# fit (campaign.twin_table), so the sim-to-real gap is the rig's nonlinear physics, not missing DOFs.
# The 4-DOF fits are `presets=[calibrated/config2_cold, ...] dofs=4`; isolator options work too,
# e.g. [resatec_new, coil_d20, rubber_new] (with dofs=4: the test screen has no yaw inertia).
presets: [calibrated6/config2_cold, calibrated6/config5_cold, calibrated6/config9_cold]
dofs: 6                      # rigid-body model of the training and hold-out runs: 4 (thesis) or 6 (+ sway, yaw)
coastdown: exponential       # the training envelope's coast-down: as measured (Section 2.4.2)
# Isolator kinds that cannot pull (pipeline.dynamics.contact): through the start and stop resonances
# the calibrated rubber screen's corners rise ~21 mm against ~9 mm of compression, so the corner
# leaves its mount (no vertical force; its shear springs stay engaged) instead of stretching it.  Rubber buffers and
# coil springs stand free.  The Resatec keeps the linear law: letting it lift too was tried (its
# dynamic stiffness unloads it within ~7 mm of rise, and the rig's law nearly so) and cost HGB
# 0.90 -> 0.77 on the hold-out with configs 2 and 3 still read `all`; retried on the fixed engine, 0.89 -> 0.81,
# configs 2 and 3 ranking their truth second (README).
# [] = the linear model throughout (the exact engine).
lift_off: [rubber, coil]
# The Resatec's vertical law in training and hold-out (the sensitivity grid stays linear): `linear`, or
# `softplus`, the virtual rig's preloaded mount (pipeline.dynamics.contact.softplus_laws): the linear
# model's kz as its tangent at the static load, carried at the preset's static secant (kz_static), so
# large motions soften as the arms unload.  The full repro with softplus: HGB hold-out 0.848 against
# 0.893, campaign 7 of 9 as on linear (configs 2 and 3 undecided instead of `all`), so not the default
# (README); Resatec runs simulate ~1.6x slower.
resatec_law: linear
max_failed_fraction: 0.001    # a sweep that loses more runs than this fails; fewer are reported, kept in runs.parquet
                             # with their error, and skipped by training and evaluation (README: the Resatec lift-off set lost 3)
waveform_sample: 12          # training runs whose waveforms are kept (canonical measurements)
chunk_size: 25               # runs per task handed to the executor

fault:
  classes: [none, F1R, F1L, F2R, F2L, all]
  # |dk| range of the faulty isolator(s); the sign is drawn (old Resatecs ~+10 %, the
  # softer coil ~-22 %, Section 4).
  size: {min: 0.08, max: 0.30}
  p_soft: 0.5                # probability that a fault softens (else stiffens)
  coupling: 1.0              # horizontal change = coupling x vertical change

nuisance:
  mass:                      # material build-up / liner wear
    enabled: true
    change: {min: 0.0, max: 0.15}
    cg_shift_x: {min: -0.05, max: 0.05}    # m along the deck, + towards discharge
    cg_shift_z: {min: 0.0, max: 0.03}      # m up
  isolator_temperature:      # elastomers soften when hot; coil springs do not
    enabled: true
    celsius: {min: 10.0, max: 40.0}
  motor_temperature:         # hot motors coast down longer (Section 3.8.1, Figure 66)
    enabled: true
    celsius: {min: 10.0, max: 40.0}
  speed:
    enabled: true
    factor: {min: 0.98, max: 1.02}
  weight_setting:
    enabled: true
    value: {min: 0.80, max: 1.00}
  motor_phase:               # phase mismatch of the second motor, degrees
    enabled: true
    deg: {min: -10.0, max: 10.0}
  motor_speed_mismatch:      # relative speed difference of the second motor
    enabled: true
    value: {min: -0.003, max: 0.003}
  motor_desync:              # below `rpm` the two motors are not pulled into step (start-up and run-down):
    enabled: true            # each gets a phase offset drawn here at standstill, fading out at `rpm`;
    deg: {min: -90.0, max: 90.0}   # the values of the rig's drive model (campaign.drive.desync_rpm)
    rpm: 250.0
  scatter:                   # corner-to-corner stiffness scatter of healthy isolators (1 sigma)
    enabled: true
    sigma: 0.02
  noise:                     # measurement noise: family drawn, level x U(min, max) of its RMS
    enabled: true
    families: [ICP, Dysinet, IFM]
    level: {min: 0.5, max: 1.5}

temperature:
  reference_c: 12.0          # the cold condition of the campaign (Table 6)
  # Stiffness factor of an elastomer at T: 1 - alpha (T - T_ref); alpha fitted so that a
  # cold -> hot step of the campaign reproduces the Table 8 RBM frequency drops
  # (pipeline.scenarios.temperature.alpha_from_frequency_drop):
  #   rubber config 9, RBM 1-3 hot/cold = 0.938, 0.918, 0.938 over +19.2 C -> 0.0069 /C
  #   Resatec config 2, RBM 1-2 (RBM 3 is the lateral/yaw mode) 0.948, 0.978 over +19.5 C -> 0.0037 /C
  alpha_per_c: {rubber: 0.0069, resatec: 0.0037, coil: 0.0}
  damping_alpha_per_c: {rubber: 0.0069, resatec: 0.0037, coil: 0.0}
  # Motor temperature: coast-down time x (1 + gamma (T - T_ref)) and ramp-up x (1 - gamma_up (T - T_ref)).
  # Figure 66 shows the effect without numbers; +20 C -> +20 % coast-down is our choice.
  coastdown_gamma_per_c: 0.010
  rampup_gamma_per_c: 0.002

sensor_noise_rms:            # m/s^2 RMS per family (Table 17)
  ICP: 0.0098                # 1 mg
  Dysinet: 0.49              # "< 0.2 % F.S." of 50 g: half that bound
  IFM: 0.29                  # no figure given: 0.03 g, a MEMS estimate

holdout:                     # harder hold-out: nuisances beyond the training ranges
  n_runs: 600
  seed: 98765
  nuisance:
    mass: {change: {min: 0.15, max: 0.25}}
    isolator_temperature: {celsius: {min: 40.0, max: 55.0}}
    motor_temperature: {celsius: {min: 40.0, max: 50.0}}

sensitivity:                 # thesis Section 4.3.1: -25 ... +25 % in 5 % steps
  presets: [resatec_new, coil_d20, rubber_new]   # the thesis's own (uncalibrated) presets, as it did
  dk: [-0.25, -0.20, -0.15, -0.10, -0.05, 0.05, 0.10, 0.15, 0.20, 0.25]
  sweeps: [all, F1R, F1L, F2R, F2L]
  coupling: 1.0
  coastdown: linear          # the thesis's model
  dofs: 4                    # the thesis's model: its 4-DOF (x, z, pitch, roll)
  lift_off: []               # the thesis's model: linear isolators
