drive:
  # The exciter: a stationary Gaussian random force at the drive point (an
  # electrodynamic shaker fed noise), given per direction by its one-sided PSD
  # (docs/MODEL.md §2.2a): a flat band (band_hz: [lo, hi] in Hz, rms_n in N) or a table
  # (psd: [[f_hz, S_N2_per_hz], ...], log-log interpolated). A direction left out has no
  # force. Each sample has its own realisation (the study's seed, the case, the index).
  random:
    # ASSUMPTION: the force's spectrum, from the shaker's controller or a measurement;
    # a band that holds the modes the test should excite. Drawn below (x's rms).
    x: {band_hz: [4.0, 40.0], rms_n: 2.0}
    y: {band_hz: [4.0, 40.0], rms_n: 2.0}
    # Coherence γ of x and y (0: independent, 1: one force along a fixed direction).
    coherence: 0.0
    # Cosines per direction (Shinozuka's spectral representation; default 128).
    lines: 128
{{DRIVE_AT}}
