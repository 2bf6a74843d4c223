# Validation study: Sobol' G function y = Π (|4 x_i − 2| + a_i) / (1 + a_i), x_i ~ U(0, 1),
# whose Sobol indices are known analytically (V_i = 1 / (3 (1 + a_i)²)).
name: sobol_g
description: Sobol G function, a = [0, 1, 4.5, 9, 99, 99], Saltelli design.
model: {sobol_g: {a: [0.0, 1.0, 4.5, 9.0, 99.0, 99.0]}}
sampling: {design: saltelli, samples: 8192, seed: 2}
analysis: {dip_simulations: 100, bootstrap: 200}
# An analytic model does not read the rig sections below (its study may leave them out:
# tests/fixtures/ishigami_bare.yaml); they are the 1-mode fixture of the tests.
rig:
  normalisation: contact
  basis:
    tabulated:
      modes:
        - {f_hz: 11.1, m_kg: 0.83, xi: 0.0037, phi_contact: 1.0, phi_drive: 1.7}
support: {kc: 2.4e6, gap: 0.925e-3}
friction: {model: stick_slip, mu: 0.2}
drive: {m1: 8.0e-3, m2: 16.0e-3, r: 0.02, alpha: 0.7, beta_deg: 45.0, f_hz: 15.9}
time: {dt: 3.0e-5, t_end: 2.0, t_avg: 1.0}
cases:
  - name: saltelli
    random:
      x1: {uniform: {min: 0.0, max: 1.0}}
      x2: {uniform: {min: 0.0, max: 1.0}}
      x3: {uniform: {min: 0.0, max: 1.0}}
      x4: {uniform: {min: 0.0, max: 1.0}}
      x5: {uniform: {min: 0.0, max: 1.0}}
      x6: {uniform: {min: 0.0, max: 1.0}}
