# Ingest stage: vendor files -> canonical measurements (thesis 3.9 intro, Appendix M).
# Keys map 1:1 onto pipeline.io.config.IngestConfig.
manifest: ${paths.raw}/manifest.yaml
out_dir: ${paths.measurements}
target_fs: 1200.0              # Hz, rate of every canonical measurement (QuantumX rate)
workers: 0                     # processes reading files in parallel (0: one per CPU, 1: serial)
fs_tolerance: 0.01             # relative; a file's rate further than this from the manifest's is refused
lowpass:                       # IFM anti-alias filter before resampling (thesis 3.9)
  cutoff_hz: 600.0
  order: 6                     # Butterworth order; applied forwards and backwards (filtfilt)
ifm:
  nominal_clock_hz: 100000.0   # what AnReSa claims
  true_clock_hz: 99974.0       # Appendix M best fit; a manifest clock_hz overrides it per file
  estimate_clock: false        # true: files without clock_hz get the clock their speed pulses imply vs the HBM stream
  adc_bits: 16                 # VSE002 sensor resolution (writer quantisation)
  range_g: 25.0                # VSA004 range
anomaly:                       # Appendix M: short warps of the IFM time signal
  window_s: 0.25               # short-time feature window (several cycles of the 16 Hz forcing)
  baseline_s: 4.0              # running-median baseline length
  rms_ratio: 1.4               # |log ratio| of short-time RMS to baseline beyond log(this) is anomalous (Appendix M: gain 1.6)
  zcr_ratio: 1.25              # same for the zero-crossing rate (frequency)
  rpm_jump: 0.08               # relative jump of pulse-derived rpm vs its running median
  min_channel_fraction: 0.5    # share of a module's accel channels that must agree
  min_rms_ms2: 1.0             # windows quieter than this (machine at rest) are not judged on RMS/ZCR
  margin_s: 0.1                # masked span grows by this on both sides
sync:
  event_window_s: 2.0          # half-width of the window around the strongest event used for the lag
  max_lag_s: 5.0               # lags searched within +/- this
  segment_refine_s: 0.1        # per-segment refinement (between anomalies) within +/- this of the event lag
  min_peak: 0.5                # an IFM file correlating less with the HBM stream is refused (wrong clock, wrong test)
speed:
  pulses_per_rev: 1
  edge: falling                # thesis 3.4.1: pulse when the weights are down, on the falling edge
  threshold_fraction: 0.5      # of the pulse channel's (max - min)
  max_period_s: 1.0            # no pulse for longer than this -> speed 0 (below 60 rpm)
saturation:                    # thesis 3.7.1, ICP shock saturation with coil springs
  families: [ICP]
  range_g: 50.0                # ICP range (Table 17)
  clip_fraction: 0.98          # |a| >= this * range counts as clipped
  plateau_min_run: 3           # consecutive identical samples at the record's extreme count as clipped
  spike_k: 12.0                # |diff| beyond this * local median |diff| is a shock spike
  spike_min_jump_ms2: 50.0     # ... and beyond this absolute jump per sample
  local_window_s: 1.0          # running median window for the local scale
  recovery_s: 0.2              # a flagged span extends this long after the last bad sample
  merge_gap_s: 0.05            # spans closer than this merge
catman:
  maxlines_tolerance: 1        # real exports write MAXLINES one more than the rows they hold
phases:
  min_rpm: 200.0
  steady_tol: 0.03
