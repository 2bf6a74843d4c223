# small.yaml with a hybrid basis whose fit compares Table 1's masses (not 1 kg) under unit_mass.
name: small
rig:
  normalisation: contact
  basis:
    hybrid: {model: {root_k_rot: 1.0e4, segments: [{length: 0.551, d_outer: 13.8e-3, d_inner: 9.5e-3, e: 2.14e11, rho: 8440.0}], bodies: [{at: 0.551, mass: 1.51, inertia: 1.58e-3, offset: 0.0295, k_rot: 1.0e3}], contact_at: 0.404, drive_at: {body: 0}}, measured: [{f_hz: 11.1, m_kg: 0.83, xi: 0.0037}, {f_hz: 96.0, m_kg: 0.45, xi: 0.0142}], fit: {normalisations: [contact, unit_mass], unknowns: [{path: bodies.0.mass, min: 0.3, max: 3.0, why: not weighed}]}}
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
  dt: 3.0e-5
  t_end: 2.0
  t_avg: 1.0
cases:
  - name: c1
    random:
      f: {uniform: {min: 15.65, max: 16.15}}
      g: {uniform: {min: 0.85e-3, max: 1.0e-3}}
