# A joint unknown the model never reads: an analytic model (Sobol's G) takes none of the
# rig sections, so calibrating support.gap would change nothing computed.
name: joint_analytic_rig_path
model: {sobol_g: {a: [2.0, 99.0]}}
sampling: {design: mc, samples: 40, seed: 1}
cases:
  - name: g
    random:
      x1: {uniform: {min: 0.0, max: 1.0}}
      x2: {uniform: {min: 0.0, max: 1.0}}
expect:
  - id: ratio
    case: g
    published: "extremes ratio at most 3.5"
    measure: extremes_ratio
    band: {max: 3.5}
calibration:
  samples: 40
  unknowns:
    - {path: "model.sobol_g.a[0]", what: coefficient a1, values: [1.0], bounds: 0.2 to 4, why: a test}
  joint:
    points: 4
    seed: 7
    seeds: [1, 2]
    unknowns:
      - {path: support.gap, what: the gap, min: 0.8e-3, max: 1.0e-3, why: a test}
