rig:
  # How the measured masses are normalised: `contact` (phi_contact = 1, masses referred
  # to the support point), unit_mass or max_abs.
  normalisation: contact
  basis:
    hybrid:
      # The mode SHAPES come from this beam model; the frequencies, modal masses and
      # damping from the measured list below (one entry per mode kept, ascending).
      model:
{{BEAM_MODEL}}
      # Measure on the rig, in its fluid: f_hz natural frequency (Hz), m_kg modal mass
      # (kg, in the normalisation above), xi damping ratio (fraction). Without m_kg a
      # mode takes the beam model's modal mass (check warns if its frequency is > 10 % off).
      measured:
        - {f_hz: 11.1,   m_kg: 0.83, xi: 0.0037}
        - {f_hz: 96.0,   m_kg: 0.45, xi: 0.0142}
        - {f_hz: 239.0,  m_kg: 0.25, xi: 0.015}
        - {f_hz: 500.0,  m_kg: 0.22, xi: 0.015}
        - {f_hz: 1010.0, m_kg: 0.17, xi: 0.015}
        - {f_hz: 1780.0, m_kg: 0.16, xi: 0.015}

