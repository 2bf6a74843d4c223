# Bad study: time.dt neither a number nor auto.
name: small
rig:
  normalisation: contact
  basis:
    tabulated:
      modes:
        - {f_hz: 11.1, m_kg: 0.83, xi: 0.0037, phi_contact: 1.0, phi_drive: 1.7}
        - {f_hz: 96.0, m_kg: 0.45, xi: 0.0142, phi_contact: 1.0, phi_drive: -0.03}
support:
  kc: 2.4e6
  gap: 0.925e-3
friction:
  model: stick_slip
  mu: 0.2
drive:
  m1: 8.0e-3
  m2: 16.0e-3
  r: 0.02
  alpha: 0.7
  beta_deg: 45.0
  f_hz: 15.9
time:
  dt: fast
  t_end: 2.0
  t_avg: 1.0
cases:
  - name: c1
    random:
      f: {uniform: {min: 15.65, max: 16.15}}
      g: {uniform: {min: 0.85e-3, max: 1.0e-3}}
