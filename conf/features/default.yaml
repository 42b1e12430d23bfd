# Feature recipe of thesis Section 3.9; read by pipeline.features.FeatureConfig.from_dict.
fs: 1200.0            # Hz, expected sampling rate
min_rpm: 200.0        # rpm; slower spans are left out of the PSDs (3.9.4)
steady_tol: 0.03      # relative band around operating speed counted as steady
psd_phases: [start, stop]
align: frequency      # peak slotting without fitted bands: frequency | magnitude
welch:                # scipy.signal.welch arguments (3.9.4 step 3)
  window: hann
  nperseg: 2048
  overlap: 0.75
  nfft: 8192
  scaling: density
  decimate: 8         # decimate first, block/overlap/nfft scaled alike (same 1.7 s blocks,
                      # 0.146 Hz grid); 1 = literal full-rate call. <0.5 % change in 1.5-20 Hz
peaks:                # 3.9.2 / 3.9.4 step 5
  n_peaks: 3
  search_band: [1.5, 20.0]   # Hz
  rms_band: [1.5, 20.0]      # Hz
  width_ratio: 0.7071067811865476  # width at peak / sqrt(2)
  min_rel_prominence: 0.01
  n_candidates: 8
ods:                  # operating deflection shapes by FDD (pipeline.features.ods): which corners
  enabled: true       # move together at each resonance. false = the thesis's features alone
  phases: [coast]     # coast: below min_rpm after the stop phase, to the record's end (the swing-out
                      # of the low rocking modes); start and stop work too
  n_peaks: 3
  nperseg: 4096       # 3.4 s blocks; window, overlap, nfft and peak widths as above
  search_band: [0.5, 4.0]   # Hz
  decimate: 32        # 1200 -> 37.5 Hz before the spectra: the coast modes lie below 4 Hz (grid kept)
bands:                # peak band fitting on the baseline set (peak alignment)
  min_gap: 0.75       # Hz between clusters of baseline peak frequencies
  min_support: 0.3    # fraction of baseline runs a band must appear in
  baseline_query: "fault_corner == 'none'"
orbit:                # 3.9.3 / 3.9.4 stationary stream
  band: [12.0, 20.0]  # Hz, FFT double-integration band
  trim_s: 0.5         # s trimmed from both ends
  method: polar       # polar (Eq. 33-34) | ellipse (Eq. 6-8)
  peak_distance: 0.3  # fraction of a revolution between radius extrema
ema:                  # 3.9.1
  record_s: null      # s per impact record; null = one impact per record
  window_final: 0.001 # exponential window at record end
  pretrigger_s: 0.01
  impact_threshold: 0.1
  rbm_range: [1.0, 25.0]
  flex_range: [25.0, 100.0]
  max_order: 27
  method: lscf        # lscf | lsce (sdypy-EMA)
  tol_freq: 0.01
  tol_damping: 0.05
  min_stable: 5
  max_damping: 0.3
  n_rbm_modes: 4
  n_flex_modes: 0
