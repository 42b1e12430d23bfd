# Virtual test rig (issue 4): writes the thesis's test campaign (Section 3, Tables 5/6,
# Appendices D, H, M) for configurations 1-9 as vendor files + a manifest, from the 6-DOF
# twin of pipeline/rig.  `screenwatch campaign` / pipeline.stages.campaign.run.
#
# The per-configuration twin parameters live in `configs:` below (one entry per config):
# isolator preset per corner, temperatures and tape-measured static compressions of
# Table 6, and `corners:` overrides of the twin's stiffness/damping (N/m, N s/m) plus
# `cg_shift`/`mass_change`.  A calibration (pipeline/dynamics/calibration.py) can replace
# the `configs:` block, or just fill in `corners:`, with its fitted values.
name: default
seed: 0
twin_table: conf/campaign/calibrated_twin.yaml   # `screenwatch calibrate`: per-config stiffness and CG fitted to Tables 6/8; null = the presets
out_dir: ${paths.raw}            # files go to <out_dir>/c<N>/..., manifest at <out_dir>/manifest.yaml
configs_to_write: [1, 2, 3, 4, 5, 6, 7, 8, 9]
conditions: [cold, hot]
repetitions: 5
fs_hbm: 1200.0                   # QuantumX rate (3.5)
digits: 4                        # significant digits in the catman samples (real exports ~4)
workers: 2                       # processes writing files (1: in this process)

twin:
  h: 0.000833333333333333        # RK4 step, 1/1200 s (the thesis's step; 1/2400 halves the error, doubles the time)
  fs_out: 1200.0                 # twin output rate (HBM takes it as is or decimates, IFM upsamples cubically)
  Jz: 1960.0                     # kg m^2 yaw inertia (Table 21 gives none; box estimate)
  batch_size: 90                 # tests integrated together in one vectorised RK4 batch (memory ~7 MB per test)
  tangential: true               # weights' tangential force S*Phi'' (drives the see-saw excitation)
  lateral: true                  # lateral forcing of unsynchronised motors

drive:                           # exciter geometry comes from the composed `exciter` node
  weight_setting: 0.9            # the campaign ran 90 % (3.3)
  rpm_op: 960.0
  t_pre: 3.0                     # s at rest before the start
  t_up: 4.0
  t_steady: 60.0                 # test card (Appendix H): running time 60 s
  t_post: 3.0                    # s recorded after the weights came to rest
  max_duration: 125.0
  rpm_end: 30.0                  # coast-down reaches this after t_down (exponential, 2.4.2)
  t_down: {resatec: 24.0, coil: 34.0, rubber: 29.0}   # cold, s (Figure 67: Resatec stops soonest)
  hot_factor: 1.25               # hot motors coast longer (3.8.1, Figure 66)
  tau_mismatch: 0.03             # left motor runs 2-3 degC hotter (Figure 65)
  pendulum_hz: 0.9               # see-saw frequency of a weight about its bottom position
  coulomb: 0.4                   # rad/s^2 bearing friction
  sync_kappa: 20.0               # rad/s^2 synchronisation at rpm_op (fades with speed^2)
  desync_rpm: 250.0              # start-up: motors not synchronised below this

scatter:                         # per-repetition, seeded by (seed, config, condition, repetition)
  rpm_op: 0.002                  # relative SD
  t_down: 0.03
  stiffness: 0.005
  tau_mismatch: 0.01
  temperature_drift_c: {cold: 0.75, hot: -0.5}      # degC per repetition (3.8.1: +2-4 degC by rep 5 cold)

# Twin force laws per isolator preset (pipeline/rig/isolators.py).  kz, kx, cz, cx come from
# conf/isolator/<preset>.yaml unless given here; ky/cy default to kx/cx.
isolator_types:
  resatec_new: {preset: resatec_new, law: resatec, ky: 6.0e6, cy: 30000.0, d0_mm: 40.0, s_mm: 5.0, alpha_per_c: 0.005, t_ref_c: 11.0}
  resatec_old: {preset: resatec_old, law: resatec, ky: 6.6e6, cy: 33000.0, d0_mm: 44.0, s_mm: 5.0, alpha_per_c: 0.005, t_ref_c: 11.0}
  coil_d20: {preset: coil_d20, law: coil, alpha_per_c: 0.0, t_ref_c: 11.0}
  coil_d19: {preset: coil_d19, law: coil, alpha_per_c: 0.0, t_ref_c: 11.0}
  rubber_new: {preset: rubber_new, law: rubber, d_ref_mm: 30.0, d_op_mm: 13.0, alpha_per_c: 0.007, t_ref_c: 11.0}
healthy: {resatec: resatec_new, coil: coil_d20, rubber: rubber_new}   # dk truth is relative to these

sensors:
  icp: {noise_g: 0.001, hp_hz: 0.33, hp_order: 1, range_g: 50.0}
  dysinet: {noise_g: 0.05, offset_g: 0.02, gain_error: 0.01, bandwidth_hz: 400.0}
  ifm: {noise_g: 0.03, hp_hz: 1.0, range_g: 25.0}
  shocks: {rate_hz: 6.0, rpm_band: [60.0, 420.0], peak_g: [40.0, 160.0], ring_hz: 170.0, decay_s: 0.006}
  pickup: {duty: 0.1, high_v: 2.5}

# IFM streams are huge (100 kHz, ~3.7 MB/s per module): by default only these tests get them.
# `campaign.ifm.configs=[1,2,3,4,5,6,7,8,9] campaign.ifm.conditions=[cold,hot]` writes them for
# every config (repetition 1): ~0.4 GB per config and condition at duration_s 56.
ifm:
  configs: [2]
  conditions: [cold]
  repetitions: [1]
  duration_s: 56.0               # clock seconds recorded; covers both Appendix-M events (35 s, 53 s)
  true_clock_hz: 99974.0         # Appendix M
  trigger_offset_s: 0.0263       # IFM trigger later than the HBM one (Appendix M: -2626 samples)
  trigger_jitter_s: 0.02
  anomalies: appendix_m          # appendix_m | none
  hammer: false                  # also write IFM files for the hammer tests

hammer:                          # one EMA record per config and condition (3.6, step 3)
  duration_s: 30.0
  impacts: 6
  peak_n: [1500.0, 3000.0]
  contact_s: 0.005
  point: [-0.30, 0.56, 0.10]     # m from the CG: left perimeter stiffener, off-centre
  direction: [0.35, -0.15, -0.92]

# Per configuration (Table 5 isolators, Table 6 temperatures and static compressions, degC / mm).
configs:
  1:
    description: Old/used Resatec isolators on all 4 corners.
    isolators: {F1R: resatec_old, F1L: resatec_old, F2R: resatec_old, F2L: resatec_old}
    fault_corner: all
    wooden_blocks: false
    uncompressed_mm: 351
    cold: {temperatures: {F1R: 11.2, F1L: 10.9, F2R: 10.9, F2L: 11.7}, static_compression_mm: {F1R: 43, F1L: 55, F2R: 66, F2L: 65}, motor_temperatures: {L: 11.5, R: 11.0}}
    hot: {temperatures: {F1R: 33.1, F1L: 34.5, F2R: 39.2, F2L: 38.8}, static_compression_mm: {F1R: 45, F1L: 52, F2R: 63, F2L: 62}, motor_temperatures: {L: 36.0, R: 33.5}}
    corners: {}
    cg_shift: [0.0, 0.0]
    mass_change: 0.0
  2:
    description: New Resatec isolators on all 4 corners.
    isolators: {F1R: resatec_new, F1L: resatec_new, F2R: resatec_new, F2L: resatec_new}
    fault_corner: none
    wooden_blocks: false
    uncompressed_mm: 368
    cold: {temperatures: {F1R: 11.3, F1L: 11.1, F2R: 10.5, F2L: 10.6}, static_compression_mm: {F1R: 43, F1L: 45, F2R: 64, F2L: 58}, motor_temperatures: {L: 11.5, R: 11.0}}
    hot: {temperatures: {F1R: 28.9, F1L: 27.5, F2R: 29.5, F2L: 32.9}, static_compression_mm: {F1R: 44, F1L: 45, F2R: 63, F2L: 56}, motor_temperatures: {L: 35.5, R: 33.0}}
    corners: {}
    cg_shift: [0.0, 0.0]
    mass_change: 0.0
  3:
    description: New Resatec isolators on 3 corners and old/used Resatec on F2R.
    isolators: {F1R: resatec_new, F1L: resatec_new, F2R: resatec_old, F2L: resatec_new}
    fault_corner: F2R
    wooden_blocks: false
    uncompressed_mm: 368           # F2R: 351 (the old one was shorter, Table 6 note)
    cold: {temperatures: {F1R: 17.8, F1L: 17.6, F2R: 11.4, F2L: 18.7}, static_compression_mm: {F1R: 48, F1L: 44, F2R: 75, F2L: 59}, motor_temperatures: {L: 14.5, R: 14.0}}
    hot: {temperatures: {F1R: 32.9, F1L: 30.2, F2R: 35.4, F2L: 36.3}, static_compression_mm: {F1R: 49, F1L: 43, F2R: 77, F2L: 63}, motor_temperatures: {L: 36.5, R: 34.0}}
    corners: {}
    cg_shift: [0.0, 0.0]
    mass_change: 0.0
  4:
    description: Ø19 coil springs on all 4 corners.
    isolators: {F1R: coil_d19, F1L: coil_d19, F2R: coil_d19, F2L: coil_d19}
    fault_corner: all
    wooden_blocks: false
    uncompressed_mm: 255
    cold: {temperatures: {F1R: 14.2, F1L: 14.1, F2R: 14.2, F2L: 13.9}, static_compression_mm: {F1R: 28, F1L: 33, F2R: 47, F2L: 44}, motor_temperatures: {L: 14.5, R: 14.0}}
    hot: {temperatures: {F1R: 14.1, F1L: 14.7, F2R: 14.5, F2L: 14.8}, static_compression_mm: {F1R: 27, F1L: 35, F2R: 47, F2L: 45}, motor_temperatures: {L: 36.0, R: 33.5}}
    corners: {}
    cg_shift: [0.0, 0.0]
    mass_change: 0.0
  5:
    description: Ø20 coil springs on all 4 corners.
    isolators: {F1R: coil_d20, F1L: coil_d20, F2R: coil_d20, F2L: coil_d20}
    fault_corner: none
    wooden_blocks: false
    uncompressed_mm: 255
    cold: {temperatures: {F1R: 12.2, F1L: 12.3, F2R: 11.6, F2L: 12.7}, static_compression_mm: {F1R: 25, F1L: 29, F2R: 40, F2L: 36}, motor_temperatures: {L: 11.5, R: 11.0}}
    hot: {temperatures: {F1R: 12.8, F1L: 14.1, F2R: 12.5, F2L: 14.2}, static_compression_mm: {F1R: 27, F1L: 30, F2R: 41, F2L: 37}, motor_temperatures: {L: 35.0, R: 32.5}}
    corners: {}
    cg_shift: [0.0, 0.0]
    mass_change: 0.0
  6:
    description: Ø20 coil springs on 3 corners and Ø19 on F2R (cancelled in the thesis, ICP saturation).
    isolators: {F1R: coil_d20, F1L: coil_d20, F2R: coil_d19, F2L: coil_d20}
    fault_corner: F2R
    wooden_blocks: false
    cancelled: true
    uncompressed_mm: 255
    cold: {temperatures: {F1R: 15.6, F1L: 17.1, F2R: 16.6, F2L: 16.6}, static_compression_mm: {F1R: 30, F1L: 27, F2R: 45, F2L: 39}, motor_temperatures: {L: 16.5, R: 16.0}}
    hot: {temperatures: {F1R: 15.5, F1L: 16.5, F2R: 15.8, F2L: 16.2}, static_compression_mm: {F1R: 30, F1L: 27, F2R: 47, F2L: 40}, motor_temperatures: {L: 37.0, R: 34.5}}
    corners: {}
    cg_shift: [0.0, 0.0]
    mass_change: 0.0
  7:
    description: Ø20 coil springs on 3 corners and Ø19 on F2R (ICP sensors on wooden blocks).
    isolators: {F1R: coil_d20, F1L: coil_d20, F2R: coil_d19, F2L: coil_d20}
    fault_corner: F2R
    wooden_blocks: true
    uncompressed_mm: 255
    cold: {temperatures: {F1R: 14.4, F1L: 16.3, F2R: 15.1, F2L: 16.2}, static_compression_mm: {F1R: 30, F1L: 28, F2R: 46, F2L: 40}, motor_temperatures: {L: 16.5, R: 16.0}}
    hot: {temperatures: {F1R: 16.0, F1L: 17.2, F2R: 15.4, F2L: 16.8}, static_compression_mm: {F1R: 30, F1L: 27, F2R: 47, F2L: 40}, motor_temperatures: {L: 37.0, R: 34.5}}
    corners: {}
    cg_shift: [0.0, 0.0]
    mass_change: 0.0
  8:
    description: New Ø120 rubber isolators on all 4 corners (ICP sensors on wooden blocks).
    isolators: {F1R: rubber_new, F1L: rubber_new, F2R: rubber_new, F2L: rubber_new}
    fault_corner: none
    wooden_blocks: true
    uncompressed_mm: 140
    cold: {temperatures: {F1R: 14.8, F1L: 15.0, F2R: 14.7, F2L: 15.9}, static_compression_mm: {F1R: 10, F1L: 14, F2R: 16, F2L: 12}, motor_temperatures: {L: 14.5, R: 14.0}}
    hot: {temperatures: {F1R: 31.0, F1L: 28.1, F2R: 31.7, F2L: 33.5}, static_compression_mm: {F1R: 10, F1L: 13, F2R: 15, F2L: 10}, motor_temperatures: {L: 36.0, R: 33.5}}
    corners: {}
    cg_shift: [0.0, 0.0]
    mass_change: 0.0
  9:
    description: New Ø120 rubber isolators on all 4 corners (wooden blocks removed).
    isolators: {F1R: rubber_new, F1L: rubber_new, F2R: rubber_new, F2L: rubber_new}
    fault_corner: none
    wooden_blocks: false
    uncompressed_mm: 140
    cold: {temperatures: {F1R: 11.6, F1L: 12.1, F2R: 10.4, F2L: 12.6}, static_compression_mm: {F1R: 11, F1L: 14, F2R: 17, F2L: 13}, motor_temperatures: {L: 10.4, R: 9.6}}
    hot: {temperatures: {F1R: 27.9, F1L: 30.6, F2R: 31.1, F2L: 33.8}, static_compression_mm: {F1R: 10, F1L: 14, F2R: 17, F2L: 12}, motor_temperatures: {L: 32.6, R: 31.1}}
    corners: {}
    cg_shift: [0.0, 0.0]
    mass_change: 0.0
