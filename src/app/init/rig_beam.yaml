rig:
  # How the shapes are normalised: `contact` (phi_contact = 1, masses referred to the
  # support point), unit_mass or max_abs.
  normalisation: contact
  basis:
    beam:
      # Bending modes kept per direction (the same in x and y).
      n_modes: 6
      # Modal damping ratios (fractions), mode by mode; modes past the end take the last
      # value. Measure them on the rig, in its fluid.
      # ASSUMPTION: the damping of the modes that were not measured.
      xi: [0.0037, 0.0142, 0.015]
      model:
{{BEAM_MODEL}}
      # Optional: measured modes to compare with (`wearwork modes`), not simulated.
      measured:
        - {f_hz: 11.1, m_kg: 0.83, xi: 0.0037}
        - {f_hz: 96.0, m_kg: 0.45, xi: 0.0142}

