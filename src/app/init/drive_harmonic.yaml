drive:
  # The exciter: a prescribed harmonic force at the drive point (an electrodynamic
  # shaker), F_x = A_x cos(2π f t + φ_x), F_y likewise (docs/MODEL.md §2.7).
  harmonic:
    # Drive frequency f (Hz); drawn below.
    f_hz: {{F_HZ}}
    # ASSUMPTION: the force amplitudes (N) and phases (degrees), from the shaker's
    # controller; 90° between x and y makes an elliptic orbit.
    fx: {amplitude_n: 4.0, phase_deg: 0.0}
    fy: {amplitude_n: 2.0, phase_deg: 90.0}
    # Optional further harmonics of f (order ≥ 2, each once):
    # harmonics:
    #   - {order: 2, fx: {amplitude_n: 0.2, phase_deg: 0.0}}
{{DRIVE_AT}}
