rig:
  # How the modal masses below are normalised. `contact`: every shape is scaled so that
  # phi_contact = 1 (masses referred to the support point; checked). Others: unit_mass,
  # max_abs, as_given (taken as written, not checked).
  normalisation: contact
  basis:
    tabulated:
      # One entry per bending mode kept (the same modes in x and in y). Measure them on
      # the rig, in its fluid (a shaker or hammer test at the support point):
      #   f_hz         natural frequency (Hz)
      #   m_kg         modal mass (kg) in the normalisation above
      #   xi           damping ratio (fraction)
      #   phi_contact  mode shape at the support point (1 with `contact`)
      #   phi_drive    mode shape at the point where the exciter acts (same scaling)
      #   k_n_per_m    optional: modal stiffness (N/m), checked against m (2 pi f)^2
      # ASSUMPTION: the shapes at the drive point (phi_drive) usually come from a beam
      # model of the rig (`wearwork init --basis hybrid` computes them); say so below.
      modes:
        - {f_hz: 11.1,   m_kg: 0.83, xi: 0.0037, phi_contact: 1.0, phi_drive: 1.738}
        - {f_hz: 96.0,   m_kg: 0.45, xi: 0.0142, phi_contact: 1.0, phi_drive: -0.0273}
        - {f_hz: 239.0,  m_kg: 0.25, xi: 0.015,  phi_contact: 1.0, phi_drive: -0.0895}
        - {f_hz: 500.0,  m_kg: 0.22, xi: 0.015,  phi_contact: 1.0, phi_drive: -0.0372}
        - {f_hz: 1010.0, m_kg: 0.17, xi: 0.015,  phi_contact: 1.0, phi_drive: -0.0454}
        - {f_hz: 1780.0, m_kg: 0.16, xi: 0.015,  phi_contact: 1.0, phi_drive: 0.0787}

