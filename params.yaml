paths:
  root: .
  data: ./data
  sim: ./data/sim
  raw: ./data/raw
  measurements: ./data/measurements
  features: ./data/features
  models: ./models
  reports: ./reports
  reference: ./data/reference
  paired: ./data/paired
isolator:
  name: rubber_new
  kind: rubber
  n_per_corner: 1
  kz: 330000.0
  kx: 165000.0
  cz: 1650.0
  cx: 825.0
  corners: {}
exciter:
  kind: side_motors
  working_moment_kgcm: 906.0
  weight_setting: 1.0
  alpha_deg: 50.0
  e: 0.614
  f: 0.527
  g:
  - 0.0
  - 0.0
  offset_deg: 0.0
  speed_mismatch:
  - 0.0
  - 0.0
  phase_deg:
  - 0.0
  - 0.0
envelope:
  rpm_op: 960.0
  t_stat: 5.0
  t_up: 4.0
  t_down: 30.0
  duration: 110.0
  coastdown: linear
  rpm_end: 30.0
  h: 0.00083333333333333
screen:
  name: test_screen
  mass: 1720.0
  Jy: 1698.5006
  Jx: 673.8299
  a: 1.144
  b: 1.886
  c: 0.676
  w: 1.125
  beta_deg: 0.0
  zeta: 1.0
  g: 9.81
sim:
  fs: 1200.0
  engine: exact
  nonlinear: false
  outputs:
  - acc
  - disp
  - vel
  dofs: 4
scenarios:
  seed: 1234
  n_runs: 24000
  repeats: 3
  presets:
  - calibrated6/config2_cold
  - calibrated6/config5_cold
  - calibrated6/config9_cold
  dofs: 6
  coastdown: exponential
  lift_off:
  - rubber
  - coil
  resatec_law: linear
  max_failed_fraction: 0.001
  waveform_sample: 12
  chunk_size: 25
  fault:
    classes:
    - none
    - F1R
    - F1L
    - F2R
    - F2L
    - all
    size:
      min: 0.08
      max: 0.3
    p_soft: 0.5
    coupling: 1.0
  nuisance:
    mass:
      enabled: true
      change:
        min: 0.0
        max: 0.15
      cg_shift_x:
        min: -0.05
        max: 0.05
      cg_shift_z:
        min: 0.0
        max: 0.03
    isolator_temperature:
      enabled: true
      celsius:
        min: 10.0
        max: 40.0
    motor_temperature:
      enabled: true
      celsius:
        min: 10.0
        max: 40.0
    speed:
      enabled: true
      factor:
        min: 0.98
        max: 1.02
    weight_setting:
      enabled: true
      value:
        min: 0.8
        max: 1.0
    motor_phase:
      enabled: true
      deg:
        min: -10.0
        max: 10.0
    motor_speed_mismatch:
      enabled: true
      value:
        min: -0.003
        max: 0.003
    motor_desync:
      enabled: true
      deg:
        min: -90.0
        max: 90.0
      rpm: 250.0
    scatter:
      enabled: true
      sigma: 0.02
    noise:
      enabled: true
      families:
      - ICP
      - Dysinet
      - IFM
      level:
        min: 0.5
        max: 1.5
  temperature:
    reference_c: 12.0
    alpha_per_c:
      rubber: 0.0069
      resatec: 0.0037
      coil: 0.0
    damping_alpha_per_c:
      rubber: 0.0069
      resatec: 0.0037
      coil: 0.0
    coastdown_gamma_per_c: 0.01
    rampup_gamma_per_c: 0.002
  sensor_noise_rms:
    ICP: 0.0098
    Dysinet: 0.49
    IFM: 0.29
  holdout:
    n_runs: 600
    seed: 98765
    nuisance:
      mass:
        change:
          min: 0.15
          max: 0.25
      isolator_temperature:
        celsius:
          min: 40.0
          max: 55.0
      motor_temperature:
        celsius:
          min: 40.0
          max: 50.0
  sensitivity:
    presets:
    - resatec_new
    - coil_d20
    - rubber_new
    dk:
    - -0.25
    - -0.2
    - -0.15
    - -0.1
    - -0.05
    - 0.05
    - 0.1
    - 0.15
    - 0.2
    - 0.25
    sweeps:
    - all
    - F1R
    - F1L
    - F2R
    - F2L
    coupling: 1.0
    coastdown: linear
    dofs: 4
    lift_off: []
features:
  fs: 1200.0
  min_rpm: 200.0
  steady_tol: 0.03
  psd_phases:
  - start
  - stop
  align: frequency
  welch:
    window: hann
    nperseg: 2048
    overlap: 0.75
    nfft: 8192
    scaling: density
    decimate: 8
  peaks:
    n_peaks: 3
    search_band:
    - 1.5
    - 20.0
    rms_band:
    - 1.5
    - 20.0
    width_ratio: 0.7071067811865476
    min_rel_prominence: 0.01
    n_candidates: 8
  ods:
    enabled: true
    phases:
    - coast
    n_peaks: 3
    nperseg: 4096
    search_band:
    - 0.5
    - 4.0
    decimate: 32
  bands:
    min_gap: 0.75
    min_support: 0.3
    baseline_query: fault_corner == 'none'
  orbit:
    band:
    - 12.0
    - 20.0
    trim_s: 0.5
    method: polar
    peak_distance: 0.3
  ema:
    record_s: null
    window_final: 0.001
    pretrigger_s: 0.01
    impact_threshold: 0.1
    rbm_range:
    - 1.0
    - 25.0
    flex_range:
    - 25.0
    - 100.0
    max_order: 27
    method: lscf
    tol_freq: 0.01
    tol_damping: 0.05
    min_stable: 5
    max_damping: 0.3
    n_rbm_modes: 4
    n_flex_modes: 0
model:
  corner_state:
    regressor: hgb
    band: 0.05
    k_features: null
    physics:
      alpha_per_c:
        rubber: 0.0069
        resatec: 0.0037
        coil: 0.0
      reference_c: 12.0
      estimate_mass: true
    modes:
      max_modes: 4
      min_gap: 0.05
      min_support: 0.1
      baseline: none
    contrasts: true
  name: svm
  max_search_rows: 6000
  max_train_rows: null
  estimator:
    _target_: pipeline.learn.svm.make_svm
    k_features: 20
    C: 10.0
    gamma: scale
    kernel: rbf
    class_weight: balanced
    calibration_method: temperature
    calibration_cv: 3
    random_state: 0
    scaler: standard
    physics:
      alpha_per_c:
        rubber: 0.0069
        resatec: 0.0037
        coil: 0.0
      reference_c: 12.0
      estimate_mass: true
    modes:
      max_modes: 4
      min_gap: 0.05
      min_support: 0.1
      baseline: none
    contrasts: true
  search:
    enabled: true
    cv: 4
    scoring: f1_macro
    n_jobs: 1
    grid:
      C:
      - 1.0
      - 10.0
      - 100.0
      gamma:
      - scale
      - 0.01
      k_features:
      - 10
      - 20
      - null
train:
  nuisance_split:
    enabled: true
    fit_max: 0.55
    score_min: 0.75
  fault_size_bins:
  - 0.08
  - 0.1
  - 0.15
  - 0.2
  - 0.3
ingest:
  manifest: ./data/raw/manifest.yaml
  out_dir: ./data/measurements
  target_fs: 1200.0
  workers: 0
  fs_tolerance: 0.01
  lowpass:
    cutoff_hz: 600.0
    order: 6
  ifm:
    nominal_clock_hz: 100000.0
    true_clock_hz: 99974.0
    estimate_clock: false
    adc_bits: 16
    range_g: 25.0
  anomaly:
    window_s: 0.25
    baseline_s: 4.0
    rms_ratio: 1.4
    zcr_ratio: 1.25
    rpm_jump: 0.08
    min_channel_fraction: 0.5
    min_rms_ms2: 1.0
    margin_s: 0.1
  sync:
    event_window_s: 2.0
    max_lag_s: 5.0
    segment_refine_s: 0.1
    min_peak: 0.5
  speed:
    pulses_per_rev: 1
    edge: falling
    threshold_fraction: 0.5
    max_period_s: 1.0
  saturation:
    families:
    - ICP
    range_g: 50.0
    clip_fraction: 0.98
    plateau_min_run: 3
    spike_k: 12.0
    spike_min_jump_ms2: 50.0
    local_window_s: 1.0
    recovery_s: 0.2
    merge_gap_s: 0.05
  catman:
    maxlines_tolerance: 1
  phases:
    min_rpm: 200.0
    steady_tol: 0.03
sensitivity:
  baseline_atol: 1.0e-12
  peak_align_tol: 0.4
  include_baseline_point: true
  stats:
  - min
  - mean
  - median
  - max
  min_repetitions: 3
  comparisons:
  - faulty: 1
    baseline: 2
    dk: 0.1
    fault: all
    isolator: resatec
  - faulty: 3
    baseline: 2
    dk: 0.1
    fault: F2R
    isolator: resatec
  - faulty: 4
    baseline: 5
    dk: -0.22
    fault: all
    isolator: coil
  - faulty: 7
    baseline: 5
    dk: -0.22
    fault: F2R
    isolator: coil
  cold_hot_configs: null
  ranking:
    weights:
      magnitude: 1.0
      correlation: 1.0
      sensitivity: 1.0
    sources:
    - simulation
    - campaign
  model_ranking:
    label: fault_corner
    group: group
    n_splits: 3
    n_repeats: 3
    seed: 0
    mi_neighbors: 3
    max_rows: 5000
    scoring: balanced_accuracy
  report:
    out_dir: ./reports/sensitivity
    box_min_features: 4
    top_n: 25
    mlflow_experiment: sensitivity
evaluate:
  models:
  - svm
  - mlp
  - hgb
  - hgb_ref
  max_nan_fraction: 0.5
  ranked_k: 20
  static_threshold: 0.1
  breakdown:
    fault_size:
    - 0.08
    - 0.1
    - 0.15
    - 0.2
    - 0.3
    mass_change:
    - 0.15
    - 0.2
    - 0.25
    iso_temp_c:
    - 40.0
    - 47.5
    - 55.0
  interval:
    confidence: 0.95
    n_resamples: 2000
    seed: 0
campaign:
  name: default
  seed: 0
  twin_table: conf/campaign/calibrated_twin.yaml
  out_dir: ./data/raw
  configs_to_write:
  - 1
  - 2
  - 3
  - 4
  - 5
  - 6
  - 7
  - 8
  - 9
  conditions:
  - cold
  - hot
  repetitions: 5
  fs_hbm: 1200.0
  digits: 4
  workers: 2
  twin:
    h: 0.000833333333333333
    fs_out: 1200.0
    Jz: 1960.0
    batch_size: 90
    tangential: true
    lateral: true
  drive:
    weight_setting: 0.9
    rpm_op: 960.0
    t_pre: 3.0
    t_up: 4.0
    t_steady: 60.0
    t_post: 3.0
    max_duration: 125.0
    rpm_end: 30.0
    t_down:
      resatec: 24.0
      coil: 34.0
      rubber: 29.0
    hot_factor: 1.25
    tau_mismatch: 0.03
    pendulum_hz: 0.9
    coulomb: 0.4
    sync_kappa: 20.0
    desync_rpm: 250.0
  scatter:
    rpm_op: 0.002
    t_down: 0.03
    stiffness: 0.005
    tau_mismatch: 0.01
    temperature_drift_c:
      cold: 0.75
      hot: -0.5
  isolator_types:
    resatec_new:
      preset: resatec_new
      law: resatec
      ky: 6000000.0
      cy: 30000.0
      d0_mm: 40.0
      s_mm: 5.0
      alpha_per_c: 0.005
      t_ref_c: 11.0
    resatec_old:
      preset: resatec_old
      law: resatec
      ky: 6600000.0
      cy: 33000.0
      d0_mm: 44.0
      s_mm: 5.0
      alpha_per_c: 0.005
      t_ref_c: 11.0
    coil_d20:
      preset: coil_d20
      law: coil
      alpha_per_c: 0.0
      t_ref_c: 11.0
    coil_d19:
      preset: coil_d19
      law: coil
      alpha_per_c: 0.0
      t_ref_c: 11.0
    rubber_new:
      preset: rubber_new
      law: rubber
      d_ref_mm: 30.0
      d_op_mm: 13.0
      alpha_per_c: 0.007
      t_ref_c: 11.0
  healthy:
    resatec: resatec_new
    coil: coil_d20
    rubber: rubber_new
  sensors:
    icp:
      noise_g: 0.001
      hp_hz: 0.33
      hp_order: 1
      range_g: 50.0
    dysinet:
      noise_g: 0.05
      offset_g: 0.02
      gain_error: 0.01
      bandwidth_hz: 400.0
    ifm:
      noise_g: 0.03
      hp_hz: 1.0
      range_g: 25.0
    shocks:
      rate_hz: 6.0
      rpm_band:
      - 60.0
      - 420.0
      peak_g:
      - 40.0
      - 160.0
      ring_hz: 170.0
      decay_s: 0.006
    pickup:
      duty: 0.1
      high_v: 2.5
  ifm:
    configs:
    - 2
    conditions:
    - cold
    repetitions:
    - 1
    duration_s: 56.0
    true_clock_hz: 99974.0
    trigger_offset_s: 0.0263
    trigger_jitter_s: 0.02
    anomalies: appendix_m
    hammer: false
  hammer:
    duration_s: 30.0
    impacts: 6
    peak_n:
    - 1500.0
    - 3000.0
    contact_s: 0.005
    point:
    - -0.3
    - 0.56
    - 0.1
    direction:
    - 0.35
    - -0.15
    - -0.92
  configs:
    1:
      description: Old/used Resatec isolators on all 4 corners.
      isolators:
        F1R: resatec_old
        F1L: resatec_old
        F2R: resatec_old
        F2L: resatec_old
      fault_corner: all
      wooden_blocks: false
      uncompressed_mm: 351
      cold:
        temperatures:
          F1R: 11.2
          F1L: 10.9
          F2R: 10.9
          F2L: 11.7
        static_compression_mm:
          F1R: 43
          F1L: 55
          F2R: 66
          F2L: 65
        motor_temperatures:
          L: 11.5
          R: 11.0
      hot:
        temperatures:
          F1R: 33.1
          F1L: 34.5
          F2R: 39.2
          F2L: 38.8
        static_compression_mm:
          F1R: 45
          F1L: 52
          F2R: 63
          F2L: 62
        motor_temperatures:
          L: 36.0
          R: 33.5
      corners: {}
      cg_shift:
      - 0.0
      - 0.0
      mass_change: 0.0
    2:
      description: New Resatec isolators on all 4 corners.
      isolators:
        F1R: resatec_new
        F1L: resatec_new
        F2R: resatec_new
        F2L: resatec_new
      fault_corner: none
      wooden_blocks: false
      uncompressed_mm: 368
      cold:
        temperatures:
          F1R: 11.3
          F1L: 11.1
          F2R: 10.5
          F2L: 10.6
        static_compression_mm:
          F1R: 43
          F1L: 45
          F2R: 64
          F2L: 58
        motor_temperatures:
          L: 11.5
          R: 11.0
      hot:
        temperatures:
          F1R: 28.9
          F1L: 27.5
          F2R: 29.5
          F2L: 32.9
        static_compression_mm:
          F1R: 44
          F1L: 45
          F2R: 63
          F2L: 56
        motor_temperatures:
          L: 35.5
          R: 33.0
      corners: {}
      cg_shift:
      - 0.0
      - 0.0
      mass_change: 0.0
    3:
      description: New Resatec isolators on 3 corners and old/used Resatec on F2R.
      isolators:
        F1R: resatec_new
        F1L: resatec_new
        F2R: resatec_old
        F2L: resatec_new
      fault_corner: F2R
      wooden_blocks: false
      uncompressed_mm: 368
      cold:
        temperatures:
          F1R: 17.8
          F1L: 17.6
          F2R: 11.4
          F2L: 18.7
        static_compression_mm:
          F1R: 48
          F1L: 44
          F2R: 75
          F2L: 59
        motor_temperatures:
          L: 14.5
          R: 14.0
      hot:
        temperatures:
          F1R: 32.9
          F1L: 30.2
          F2R: 35.4
          F2L: 36.3
        static_compression_mm:
          F1R: 49
          F1L: 43
          F2R: 77
          F2L: 63
        motor_temperatures:
          L: 36.5
          R: 34.0
      corners: {}
      cg_shift:
      - 0.0
      - 0.0
      mass_change: 0.0
    4:
      description: Ø19 coil springs on all 4 corners.
      isolators:
        F1R: coil_d19
        F1L: coil_d19
        F2R: coil_d19
        F2L: coil_d19
      fault_corner: all
      wooden_blocks: false
      uncompressed_mm: 255
      cold:
        temperatures:
          F1R: 14.2
          F1L: 14.1
          F2R: 14.2
          F2L: 13.9
        static_compression_mm:
          F1R: 28
          F1L: 33
          F2R: 47
          F2L: 44
        motor_temperatures:
          L: 14.5
          R: 14.0
      hot:
        temperatures:
          F1R: 14.1
          F1L: 14.7
          F2R: 14.5
          F2L: 14.8
        static_compression_mm:
          F1R: 27
          F1L: 35
          F2R: 47
          F2L: 45
        motor_temperatures:
          L: 36.0
          R: 33.5
      corners: {}
      cg_shift:
      - 0.0
      - 0.0
      mass_change: 0.0
    5:
      description: Ø20 coil springs on all 4 corners.
      isolators:
        F1R: coil_d20
        F1L: coil_d20
        F2R: coil_d20
        F2L: coil_d20
      fault_corner: none
      wooden_blocks: false
      uncompressed_mm: 255
      cold:
        temperatures:
          F1R: 12.2
          F1L: 12.3
          F2R: 11.6
          F2L: 12.7
        static_compression_mm:
          F1R: 25
          F1L: 29
          F2R: 40
          F2L: 36
        motor_temperatures:
          L: 11.5
          R: 11.0
      hot:
        temperatures:
          F1R: 12.8
          F1L: 14.1
          F2R: 12.5
          F2L: 14.2
        static_compression_mm:
          F1R: 27
          F1L: 30
          F2R: 41
          F2L: 37
        motor_temperatures:
          L: 35.0
          R: 32.5
      corners: {}
      cg_shift:
      - 0.0
      - 0.0
      mass_change: 0.0
    6:
      description: Ø20 coil springs on 3 corners and Ø19 on F2R (cancelled in the
        thesis, ICP saturation).
      isolators:
        F1R: coil_d20
        F1L: coil_d20
        F2R: coil_d19
        F2L: coil_d20
      fault_corner: F2R
      wooden_blocks: false
      cancelled: true
      uncompressed_mm: 255
      cold:
        temperatures:
          F1R: 15.6
          F1L: 17.1
          F2R: 16.6
          F2L: 16.6
        static_compression_mm:
          F1R: 30
          F1L: 27
          F2R: 45
          F2L: 39
        motor_temperatures:
          L: 16.5
          R: 16.0
      hot:
        temperatures:
          F1R: 15.5
          F1L: 16.5
          F2R: 15.8
          F2L: 16.2
        static_compression_mm:
          F1R: 30
          F1L: 27
          F2R: 47
          F2L: 40
        motor_temperatures:
          L: 37.0
          R: 34.5
      corners: {}
      cg_shift:
      - 0.0
      - 0.0
      mass_change: 0.0
    7:
      description: Ø20 coil springs on 3 corners and Ø19 on F2R (ICP sensors on wooden
        blocks).
      isolators:
        F1R: coil_d20
        F1L: coil_d20
        F2R: coil_d19
        F2L: coil_d20
      fault_corner: F2R
      wooden_blocks: true
      uncompressed_mm: 255
      cold:
        temperatures:
          F1R: 14.4
          F1L: 16.3
          F2R: 15.1
          F2L: 16.2
        static_compression_mm:
          F1R: 30
          F1L: 28
          F2R: 46
          F2L: 40
        motor_temperatures:
          L: 16.5
          R: 16.0
      hot:
        temperatures:
          F1R: 16.0
          F1L: 17.2
          F2R: 15.4
          F2L: 16.8
        static_compression_mm:
          F1R: 30
          F1L: 27
          F2R: 47
          F2L: 40
        motor_temperatures:
          L: 37.0
          R: 34.5
      corners: {}
      cg_shift:
      - 0.0
      - 0.0
      mass_change: 0.0
    8:
      description: New Ø120 rubber isolators on all 4 corners (ICP sensors on wooden
        blocks).
      isolators:
        F1R: rubber_new
        F1L: rubber_new
        F2R: rubber_new
        F2L: rubber_new
      fault_corner: none
      wooden_blocks: true
      uncompressed_mm: 140
      cold:
        temperatures:
          F1R: 14.8
          F1L: 15.0
          F2R: 14.7
          F2L: 15.9
        static_compression_mm:
          F1R: 10
          F1L: 14
          F2R: 16
          F2L: 12
        motor_temperatures:
          L: 14.5
          R: 14.0
      hot:
        temperatures:
          F1R: 31.0
          F1L: 28.1
          F2R: 31.7
          F2L: 33.5
        static_compression_mm:
          F1R: 10
          F1L: 13
          F2R: 15
          F2L: 10
        motor_temperatures:
          L: 36.0
          R: 33.5
      corners: {}
      cg_shift:
      - 0.0
      - 0.0
      mass_change: 0.0
    9:
      description: New Ø120 rubber isolators on all 4 corners (wooden blocks removed).
      isolators:
        F1R: rubber_new
        F1L: rubber_new
        F2R: rubber_new
        F2L: rubber_new
      fault_corner: none
      wooden_blocks: false
      uncompressed_mm: 140
      cold:
        temperatures:
          F1R: 11.6
          F1L: 12.1
          F2R: 10.4
          F2L: 12.6
        static_compression_mm:
          F1R: 11
          F1L: 14
          F2R: 17
          F2L: 13
        motor_temperatures:
          L: 10.4
          R: 9.6
      hot:
        temperatures:
          F1R: 27.9
          F1L: 30.6
          F2R: 31.1
          F2L: 33.8
        static_compression_mm:
          F1R: 10
          F1L: 14
          F2R: 17
          F2L: 12
        motor_temperatures:
          L: 32.6
          R: 31.1
      corners: {}
      cg_shift:
      - 0.0
      - 0.0
      mass_change: 0.0
calibration:
  write: true
  outputs:
    screen_dir: conf/screen/calibrated
    isolator_dir: conf/isolator/calibrated
    twin_table: conf/campaign/calibrated_twin.yaml
    report_dir: reports/calibration
  static_tol_mm: 2.0
  freq_sigma_rel: 0.01
  freq_tol_rel: 0.05
  damping_sigma_rel: 0.2
  bounds:
    kz_static:
    - 0.2
    - 5.0
    kz_static.L:
    - 0.8
    - 1.25
    dyn_ratio:
    - 1.0
    - 12.0
    kx:
    - 0.3
    - 3.0
    cg_along:
    - -0.3
    - 0.3
    cg_up:
    - -0.2
    - 0.2
    Jy:
    - 0.7
    - 1.3
    Jx:
    - 0.7
    - 1.3
    zeta:
    - 0.05
    - 20.0
  types:
    resatec:
      preset: resatec_new
      dyn_ratio0: 2.956
      free:
      - kz_static
      - kz_static.L
      - cg_along
      - dyn_ratio
      - Jx
      - Jy
    coil:
      preset: coil_d20
      dyn_ratio0: 1.0
      free:
      - kz_static
      - kz_static.L
      - cg_along
      - dyn_ratio
      - Jx
      - Jy
      bounds:
        dyn_ratio:
        - 1.0
        - 1.15
    rubber:
      preset: rubber_new
      dyn_ratio0: 1.0
      free:
      - kz_static
      - kz_static.L
      - cg_along
      - dyn_ratio
      - Jx
      - Jy
  twin:
    Jz: 1960.0
    bounds:
      ky:
      - 0.05
      - 50.0
      Jz:
      - 0.52
      - 1.21
    types:
      resatec:
        ky_over_kx: 21.5
      coil:
        ky_over_kx: 1.0
      rubber:
        ky_over_kx: 1.0
  probe:
  - kx
  - cg_up
  fits:
    config2:
      config: 2
      type: resatec
      cold:
        static_mm:
          F1R: 43
          F1L: 45
          F2R: 64
          F2L: 58
        modes:
        - label: RBM 1
          freq_hz: 5.59
          dof: z
        - label: RBM 2
          freq_hz: 9.17
          dof: roll
          fit: auto
          twin_dof: pitch
          note: rolling with some pitching (Section 4.2)
          twin_note: 'paired with the pitch mode: with the lateral stiffness RBM 3
            needs, roll sways with y at ~3.3 Hz (a mode Table 8 does not list); read
            as roll, RBM 2 needs kx x25 (surge at 26 Hz, above the running speed)
            and misses Table 6 by up to 4.7 mm'
        - label: RBM 3
          freq_hz: 19.37
          dof: null
          twin_dof: lateral
          twin_note: 'yaw with lateral sway: the Resatec''s lateral stiffness'
          note: 'lateral/yaw (Section 4.2, Figure 105): no lateral DOF in the 4-DOF
            model'
      hot:
        static_mm:
          F1R: 44
          F1L: 45
          F2R: 63
          F2L: 56
        modes:
        - label: RBM 1
          freq_hz: 5.3
          dof: z
        - label: RBM 2
          freq_hz: 8.97
          dof: roll
          fit: auto
          twin_dof: pitch
          note: rolling with some pitching (Section 4.2)
          twin_note: 'paired with the pitch mode: with the lateral stiffness RBM 3
            needs, roll sways with y at ~3.3 Hz (a mode Table 8 does not list); read
            as roll, RBM 2 needs kx x25 (surge at 26 Hz, above the running speed)
            and misses Table 6 by up to 4.7 mm'
        - label: RBM 3
          freq_hz: 19.46
          dof: null
          twin_dof: lateral
          twin_note: 'yaw with lateral sway: the Resatec''s lateral stiffness'
          note: 'lateral/yaw (Section 4.2, Figure 105): no lateral DOF in the 4-DOF
            model'
    config5:
      config: 5
      type: coil
      cold:
        static_mm:
          F1R: 25
          F1L: 29
          F2R: 40
          F2L: 36
        modes:
        - label: RBM 1
          freq_hz: 2.82
          dof: z
        - label: RBM 2
          freq_hz: 4.47
          dof: roll
          fit: auto
        - label: RBM 3
          freq_hz: 5.16
          dof: pitch
      hot:
        static_mm:
          F1R: 27
          F1L: 30
          F2R: 41
          F2L: 37
        modes:
        - label: RBM 1
          freq_hz: 2.82
          dof: z
        - label: RBM 2
          freq_hz: 4.4
          dof: roll
          fit: auto
        - label: RBM 3
          freq_hz: 5.16
          dof: pitch
    config9:
      config: 9
      type: rubber
      cold:
        static_mm:
          F1R: 11
          F1L: 14
          F2R: 17
          F2L: 13
        modes:
        - label: RBM 1
          freq_hz: 5.06
          dof: z
        - label: RBM 2
          freq_hz: 5.63
          dof: roll
          fit: auto
        - label: RBM 3
          freq_hz: 8.34
          dof: pitch
      hot:
        static_mm:
          F1R: 10
          F1L: 14
          F2R: 17
          F2L: 12
        modes:
        - label: RBM 1
          freq_hz: 4.75
          dof: z
        - label: RBM 2
          freq_hz: 5.17
          dof: roll
          fit: auto
        - label: RBM 3
          freq_hz: 7.82
          dof: pitch
  checks:
    config1:
      config: 1
      from: config2
      changes:
        all:
          kz: 1.1
          kx: 1.1
      cold:
        static_mm:
          F1R: 43
          F1L: 55
          F2R: 66
          F2L: 65
        freq_change_pct:
          RBM 1: 11.4
          RBM 2: 16.7
          RBM 3: 3.3
      hot:
        static_mm:
          F1R: 45
          F1L: 52
          F2R: 63
          F2L: 62
        freq_change_pct:
          RBM 1: 1.1
          RBM 2: 4.0
          RBM 3: -0.1
    config3:
      config: 3
      from: config2
      changes:
        F2R:
          kz: 1.1
          kx: 1.1
      note: 'Table 6 footnote: the F2R Resatec''s uncompressed length was 351 mm,
        not the 368 mm the 75/77 mm are taken from'
      cold:
        static_mm:
          F1R: 48
          F1L: 44
          F2R: 75
          F2L: 59
        alt_static_mm:
          F2R: 58
        freq_change_pct:
          RBM 1: -1.7
          RBM 2: 0.7
          RBM 3: 1.2
      hot:
        static_mm:
          F1R: 49
          F1L: 43
          F2R: 77
          F2L: 63
        alt_static_mm:
          F2R: 60
        freq_change_pct:
          RBM 1: -1.3
          RBM 2: -1.3
          RBM 3: -1.3
    config4:
      config: 4
      from: config5
      changes:
        all:
          kz: 0.82143
          kx: 0.88889
          kind: coil
      cold:
        static_mm:
          F1R: 28
          F1L: 33
          F2R: 47
          F2L: 44
        freq_change_pct:
          RBM 1: -12.4
          RBM 2: -10.3
          RBM 3: -16.4
      hot:
        static_mm:
          F1R: 27
          F1L: 35
          F2R: 47
          F2L: 45
        freq_change_pct:
          RBM 1: -12.1
          RBM 2: -8.1
          RBM 3: -16.1
    config6:
      config: 6
      from: config5
      changes:
        F2R:
          kz: 0.82143
          kx: 0.88889
          kind: coil
      note: test cancelled (ICP saturation); compressions only
      cold:
        static_mm:
          F1R: 30
          F1L: 27
          F2R: 45
          F2L: 39
      hot:
        static_mm:
          F1R: 30
          F1L: 27
          F2R: 47
          F2L: 40
    config7:
      config: 7
      from: config5
      changes:
        F2R:
          kz: 0.82143
          kx: 0.88889
          kind: coil
      cold:
        static_mm:
          F1R: 30
          F1L: 28
          F2R: 46
          F2L: 40
        freq_change_pct:
          RBM 1: -5.0
          RBM 2: -4.0
          RBM 3: -1.8
      hot:
        static_mm:
          F1R: 30
          F1L: 27
          F2R: 47
          F2L: 40
        freq_change_pct:
          RBM 1: -4.9
          RBM 2: -3.2
          RBM 3: -1.9
    config8:
      config: 8
      from: config9
      changes: {}
      note: same rubber buffers as config 9, ICP sensors on wooden blocks
      cold:
        static_mm:
          F1R: 10
          F1L: 14
          F2R: 16
          F2L: 12
      hot:
        static_mm:
          F1R: 10
          F1L: 13
          F2R: 15
          F2L: 10
score:
  inputs: []
  model: models:/isolator-locator@hgb
  out_dir: ./reports/score
  max_nan_fraction: 0.5
  nan_count: quality
  plots: true
  plot_signal: pitch_R
  workers: 1
  keep_ingested: false
  fail_on_unscorable: true
  report:
  - md
  - html
  reference: []
  check_units: true
  reference_max_age_days: 365
reference:
  seed: 20261218
  commissioning_c:
    min: 10.0
    max: 25.0
  datasets:
  - training
  - holdout
  drift:
    training:
      min: 0.0
      max: 0.0
    holdout:
      min: 0.0
      max: 0.0
  campaign:
    configs:
      resatec: 2
      coil: 5
      rubber: 8
    condition: cold
plot:
  inputs: []
  out_dir: ./reports/features
executor:
  kind: local
  n_workers: 2
tracking:
  uri: sqlite:///./mlflow.db
  artifacts: ./mlartifacts
  registered_model: isolator-locator
seed: 0
option_overrides: {}
out: null
format: table
