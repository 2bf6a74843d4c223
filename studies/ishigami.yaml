# Validation study: the Ishigami function y = sin x1 + a sin² x2 + b x3⁴ sin x1 with
# x_i ~ U[−π, π], a = 7, b = 0.1, whose Sobol indices are known analytically
# (S1 = 0.3139, 0.4424, 0; ST = 0.5576, 0.4424, 0.2437). Runs the whole pipeline —
# design, samples, sensitivity indices — against them: `wearwork run studies/ishigami.yaml`.
name: ishigami
description: Ishigami test function (a = 7, b = 0.1) with a Saltelli design.
model: {ishigami: {a: 7.0, b: 0.1}}
sampling: {design: saltelli, samples: 8192, seed: 1}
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
      x1: {uniform: {min: -3.141592653589793, max: 3.141592653589793}}
      x2: {uniform: {min: -3.141592653589793, max: 3.141592653589793}}
      x3: {uniform: {min: -3.141592653589793, max: 3.141592653589793}}
  - name: given_data
    description: 4096 Sobol points, first-order indices from the given sample.
    set: {sampling.design: sobol, sampling.samples: 4096}
    random:
      x1: {uniform: {min: -3.141592653589793, max: 3.141592653589793}}
      x2: {uniform: {min: -3.141592653589793, max: 3.141592653589793}}
      x3: {uniform: {min: -3.141592653589793, max: 3.141592653589793}}
  - name: given_data_mc
    description: The same with 4096 Monte Carlo points, to compare the designs' convergence.
    set: {sampling.design: mc, sampling.samples: 4096}
    random:
      x1: {uniform: {min: -3.141592653589793, max: 3.141592653589793}}
      x2: {uniform: {min: -3.141592653589793, max: 3.141592653589793}}
      x3: {uniform: {min: -3.141592653589793, max: 3.141592653589793}}
